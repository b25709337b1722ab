#!/usr/bin/env bash
# End-to-end checks of the `lao` CLI: exit codes, one clear error line for bad input, and a full
# phantom -> compute -> render run whose outputs are checked (NRRD header, PNG signature and size).
# Usage: cli-tests.sh <path to lao>
set -u
lao=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
pass=0
fail=0

check() { # check NAME EXPECTED_STATUS REGEX -- command...
  local name=$1 want=$2 regex=$3
  shift 4
  local out status
  out=$("$@" 2>&1)
  status=$?
  if [ "$status" -ne "$want" ]; then
    echo "FAIL $name: exit $status, expected $want; output: $out"
    fail=$((fail + 1))
  elif ! grep -Eq -- "$regex" <<<"$out"; then
    echo "FAIL $name: output does not match /$regex/: $out"
    fail=$((fail + 1))
  else
    echo "ok   $name"
    pass=$((pass + 1))
  fi
}

check1() { # check1 NAME EXPECTED_STATUS REGEX -- command...: as check, and the output is exactly one line
  local name=$1 lines
  lines=$("${@:5}" 2>&1 | wc -l)
  if [ "$lines" -ne 1 ]; then
    echo "FAIL $name: $lines lines of output, expected one"
    fail=$((fail + 1))
  else
    check "$@"
  fi
}

check help 0 "commands:" -- "$lao" --help
check no-args 2 "usage: lao" -- "$lao"
check unknown-command 2 "unknown command 'bogus'" -- "$lao" bogus
check render-help 0 "--clip-mode" -- "$lao" render --help
check missing-input 1 "^lao: error: .*/no/such/folder" -- "$lao" info "$tmp/no/such/folder"
check unknown-option 1 "unknown option '--radious'" -- "$lao" compute x -o y --radious 3

check phantom 0 "wrote" -- "$lao" phantom -o "$tmp/ph.nrrd" --size 32
check info 0 "dimensions: 32 x 32 x 32" -- "$lao" info "$tmp/ph.nrrd"
check compute 0 "wrote" -- "$lao" compute "$tmp/ph.nrrd" -o "$tmp/light.nrrd" --rays octahedron-vertices:0 --radius 6
check light-header 0 "kinds: vector domain domain domain" -- awk 'NF == 0 { exit } { print }' "$tmp/light.nrrd"
check compute-cpu 0 "wrote" -- "$lao" compute "$tmp/ph.nrrd" -o "$tmp/light-cpu.nrrd" --backend cpu \
  --rays octahedron-vertices:0 --radius 6
check light-traced-key 0 "^lao_traced:=voxels a visible cell reads; the others hold 1.0" -- \
  awk 'NF == 0 { exit } { print }' "$tmp/light-cpu.nrrd"
check compute-all-voxels 0 "wrote" -- "$lao" compute "$tmp/ph.nrrd" -o "$tmp/light-all.nrrd" --backend cpu \
  --rays octahedron-vertices:0 --radius 6 --all-voxels
check light-all-key 0 "^lao_traced:=all voxels$" -- awk 'NF == 0 { exit } { print }' "$tmp/light-all.nrrd"
check1 all-voxels-lod 1 "^lao: error: --all-voxels traces the full-resolution grid: it works with --lod full only$" -- \
  "$lao" compute "$tmp/ph.nrrd" -o "$tmp/x.nrrd" --all-voxels --lod auto
# --lod auto writes the light slab by slab: the same grid, readable by render --lao.
check compute-packed 0 "LAO \\(CPU, packed\\)" -- "$lao" compute "$tmp/ph.nrrd" -o "$tmp/light-packed.nrrd" --backend cpu \
  --lod auto --rays octahedron-vertices:0 --radius 6
check render-packed-light 0 "wrote" -- "$lao" render "$tmp/ph.nrrd" --lao "$tmp/light-packed.nrrd" -o "$tmp/img-p.png" \
  --size 24x24 --rays octahedron-vertices:0 --radius 6
rm -f "$tmp/light-all.nrrd" "$tmp/light-cpu.nrrd" "$tmp/light-packed.nrrd" "$tmp/img-p.png"
check render 0 "wrote" -- "$lao" render "$tmp/ph.nrrd" --lao "$tmp/light.nrrd" -o "$tmp/img.png" --size 40x30 \
  --rays octahedron-vertices:0 --radius 6
check png-signature 0 "^89504e470d0a1a0a0000000d4948445200000028" -- sh -c "head -c 24 '$tmp/img.png' | od -An -tx1 | tr -d ' \n'"
check render-clipped 0 "wrote" -- "$lao" render "$tmp/ph.nrrd" -o "$tmp/clip.png" --size 32x32 --rays octahedron-vertices:0 \
  --clip superior:0.3 --clip 0,0,0,1,0,0 --clip-mode context --shading lao+phong --view superior --projection perspective

# A raw NRRD (what lao phantom writes) is read slab by slab with --lod auto; a NIfTI is read whole; the
# light's data is the same byte for byte (the headers differ only in NIfTI's signed zeros).
check phantom-nii 0 "wrote" -- "$lao" phantom -o "$tmp/ph.nii.gz" --size 32
check streamed 0 "reading .*ph.nrrd slab by slab" -- "$lao" compute "$tmp/ph.nrrd" -o "$tmp/l-raw.nrrd" --lod auto \
  --backend cpu --verbose
check not-streamed 0 "ph.nii.gz whole, not slab by slab: only raw NRRD and MetaImage" -- "$lao" compute \
  "$tmp/ph.nii.gz" -o "$tmp/l-nii.nrrd" --lod auto --backend cpu --verbose
payload() { tail -c +$(($(grep -abx '' "$1" | head -1 | cut -d: -f1) + 2)) "$1"; }
if cmp -s <(payload "$tmp/l-raw.nrrd") <(payload "$tmp/l-nii.nrrd"); then
  echo "ok   streamed-light-equals-whole"; pass=$((pass + 1))
else
  echo "FAIL streamed-light-equals-whole: the light data differ"; fail=$((fail + 1))
fi
check info-streamed 0 "read slab by slab" -- "$lao" info "$tmp/ph.nrrd"
check render-streamed 0 "reading .*ph.nrrd slab by slab" -- "$lao" render "$tmp/ph.nrrd" -o "$tmp/i-raw.png" \
  --lod auto --backend cpu --size 48x40 --verbose
check render-whole 0 "wrote" -- "$lao" render "$tmp/ph.nii.gz" -o "$tmp/i-nii.png" --lod auto --backend cpu --size 48x40
check render-streamed-equals-whole 0 "PSNR inf dB" -- "$lao" compare "$tmp/i-raw.png" "$tmp/i-nii.png"
rm -f "$tmp/l-raw.nrrd" "$tmp/l-nii.nrrd" "$tmp/ph.nii.gz" "$tmp/i-raw.png" "$tmp/i-nii.png"
# --clip-from: the light made for those planes, then the move to --clip's re-lights its region; on the CPU
# the file equals a direct run for --clip's planes byte for byte.
check clip-from 0 "move to --clip's planes: region update, [0-9]+ points" -- "$lao" compute "$tmp/ph.nrrd" \
  -o "$tmp/moved.nrrd" --backend cpu --rays octahedron-vertices:0 --radius 6 --clip superior:0.3 --clip-from superior:0.4
check clip-direct 0 "wrote" -- "$lao" compute "$tmp/ph.nrrd" -o "$tmp/direct.nrrd" --backend cpu \
  --rays octahedron-vertices:0 --radius 6 --clip superior:0.3
check clip-from-equals-direct 0 "^same$" -- sh -c "cmp -s '$tmp/moved.nrrd' '$tmp/direct.nrrd' && echo same"
check clip-from-gl 0 "move to --clip's planes: region update" -- "$lao" compute "$tmp/ph.nrrd" -o "$tmp/moved-gl.nrrd" \
  --backend gl --lod auto --rays octahedron-vertices:0 --radius 6 --clip superior:0.3 --clip-from superior:0.4
check1 bad-clip-from 1 "^lao: error: --clip-from '0,0,0,0,0,0': expected a normal of length in" -- "$lao" compute \
  "$tmp/ph.nrrd" -o "$tmp/x.nrrd" --clip-from 0,0,0,0,0,0
rm -f "$tmp/moved.nrrd" "$tmp/direct.nrrd" "$tmp/moved-gl.nrrd"
check compute-gl 0 "LAO \\(GL\\): 6 directions" -- "$lao" compute "$tmp/ph.nrrd" -o "$tmp/light-gl.nrrd" --backend gl \
  --rays octahedron-vertices:0 --radius 6
check render-gl 0 "wrote" -- "$lao" render "$tmp/ph.nrrd" -o "$tmp/img-gl.png" --backend gl --size 40x30 \
  --rays octahedron-vertices:0 --radius 6 --clip superior:0.3
check progressive 0 "LAO \\(CPU\\): 2 directions" -- "$lao" compute "$tmp/ph.nrrd" -o "$tmp/light-p.nrrd" --backend cpu \
  --progressive 2
check bad-backend 1 "--backend 'vulkan': expected auto, cpu or gl" -- "$lao" compute "$tmp/ph.nrrd" -o "$tmp/x.nrrd" --backend vulkan
check gl-packed 0 "LAO \\(GL, packed\\): 6 directions" -- "$lao" compute "$tmp/ph.nrrd" -o "$tmp/light-glp.nrrd" \
  --backend gl --lod auto --rays octahedron-vertices:0 --radius 6
check render-gl-packed 0 "wrote" -- "$lao" render "$tmp/ph.nrrd" -o "$tmp/img-glp.png" --backend gl --budget 1 \
  --size 32x32 --rays octahedron-vertices:0 --radius 6
check light-lod 0 "LAO \\(CPU, packed\\): 6 directions over [0-9]+ points" -- "$lao" compute "$tmp/ph.nrrd" -o "$tmp/light-ll.nrrd" \
  --backend cpu --lod auto --light-lod 0.7 --rays octahedron-vertices:0 --radius 6
check progressive-packed 0 "LAO \\(CPU, packed\\): 2 directions" -- "$lao" compute "$tmp/ph.nrrd" -o "$tmp/light-pp.nrrd" \
  --backend cpu --lod auto --progressive 2 --rays octahedron-vertices:0 --radius 6
check light-lod-gl 1 "--light-lod runs on the CPU engine only" -- "$lao" compute "$tmp/ph.nrrd" -o "$tmp/x.nrrd" --backend gl \
  --lod auto --light-lod 0.5
check bad-light-lod 1 "--light-lod 2: expected a value in" -- "$lao" compute "$tmp/ph.nrrd" -o "$tmp/x.nrrd" --lod auto \
  --light-lod 2
check light-lod-needs-auto 1 "--light-lod needs --lod auto" -- "$lao" compute "$tmp/ph.nrrd" -o "$tmp/x.nrrd" --light-lod 0.5
check render-vtk-no-x 2 "needs an X server" -- env -u DISPLAY "$lao" render "$tmp/ph.nrrd" -o "$tmp/x.png" --renderer vtk
check bad-renderer 1 "--renderer 'ospray': expected own, vtk or vtk-shade" -- "$lao" render "$tmp/ph.nrrd" -o "$tmp/x.png" --renderer ospray
if command -v xvfb-run >/dev/null; then # the same image through VTK's GPU ray caster (CI installs Xvfb)
  # Every shading mode through VTK's GPU ray caster against the own renderer, same camera (jitter off on
  # both: they start their rays at different places, so their jitter patterns differ). A 64^3 phantom: on
  # the 32^3 one a voxel spans two pixels and the gradient of phong, taken from +-1/2 voxel around samples
  # that lie at different places along the two renderers' rays, differs by up to 66 of 255 (30 dB).
  check phantom-64 0 "wrote" -- "$lao" phantom -o "$tmp/ph64.nrrd" --size 64
  for mode in lao lao+phong phong none; do
    check "render-own-$mode" 0 "wrote" -- "$lao" render "$tmp/ph64.nrrd" -o "$tmp/own-$mode.png" --size 64x64 \
      --backend cpu --rays octahedron-vertices:0 --radius 6 --shading "$mode" --no-jitter
    check "render-vtk-$mode" 0 "wrote" -- xvfb-run -a -s "-screen 0 640x480x24 -noreset" "$lao" render "$tmp/ph64.nrrd" \
      -o "$tmp/vtk-$mode.png" --size 64x64 --backend cpu --rays octahedron-vertices:0 --radius 6 --renderer vtk \
      --shading "$mode" --no-jitter
    check "vtk-matches-own-$mode" 0 "PSNR ([4-9][0-9])" -- "$lao" compare "$tmp/own-$mode.png" "$tmp/vtk-$mode.png"
  done
  # VTK's own gradient shading (3D Slicer's default look) against the own Blinn-Phong: close, not equal
  # (VTK's light model and gradients differ).
  check render-vtk-shade 0 "wrote" -- xvfb-run -a -s "-screen 0 640x480x24 -noreset" "$lao" render "$tmp/ph64.nrrd" \
    -o "$tmp/vtk-shade.png" --size 64x64 --renderer vtk-shade
  check vtk-shade-near-own 0 "PSNR (2[0-9]|[3-9][0-9])" -- "$lao" compare "$tmp/own-phong.png" "$tmp/vtk-shade.png"
else
  echo "skip render-vtk: xvfb-run is not installed (scripts/bootstrap installs it)"
fi
check compare-sizes 1 "is 40x30: expected the size of" -- "$lao" compare "$tmp/clip.png" "$tmp/img.png"
check overwrite-input 1 "is the input" -- "$lao" render "$tmp/ph.nrrd" -o "$tmp/ph.nrrd"
check bad-preset 1 "preset 'CT-Nothing' not found; available: .*ct-bone" -- "$lao" render "$tmp/ph.nrrd" -o "$tmp/x.png" --preset CT-Nothing
check bad-size 1 "--size '10': expected WxH" -- "$lao" render "$tmp/ph.nrrd" -o "$tmp/x.png" --size 10
check bad-clip 1 "side 'top' is not" -- "$lao" render "$tmp/ph.nrrd" -o "$tmp/x.png" --clip top:0.5
check bad-radius 1 "--radius -2: expected a value in" -- "$lao" compute "$tmp/ph.nrrd" -o "$tmp/x.nrrd" --radius -2
check wrong-grid-lao 1 "is on another grid" -- sh -c "'$lao' phantom -o '$tmp/ph2.nrrd' --size 24 >/dev/null 2>&1 &&
  '$lao' render '$tmp/ph2.nrrd' --lao '$tmp/light.nrrd' -o '$tmp/x.png'"
check missing-output-dir 1 "output folder .* does not exist" -- "$lao" render "$tmp/ph.nrrd" -o "$tmp/none/x.png"
# Options on CLI11: ranges in the help, one error line naming the option, the value and what is expected.
check help-table-range 0 "--radius MM .*\\[0\\.001, 10000\\]" -- "$lao" compute --help
check help-offset-range 0 "\\[0, 0\\.999 x radius\\] mm" -- "$lao" render --help
check help-light-lod 0 "--light-lod X\\|off +CPU engine with auto multiresolution" -- "$lao" compute --help
check help-progressive 0 "--progressive N +stop after the first N ray directions" -- "$lao" render --help
check help-progressive-engines 0 "on every engine, --lod full or auto" -- "$lao" render --help
check help-renderer 0 "needs an X server" -- "$lao" render --help
check help-phantom 0 "same spacing\); \\[16, 4096\\] \\(default 128\\)" -- "$lao" phantom --help
check1 bad-offset 1 "^lao: error: --offset 20: expected a value in \\[0, 9\\.99\\] mm$" -- "$lao" compute "$tmp/ph.nrrd" -o "$tmp/x.nrrd" \
  --offset 20
check1 bad-offset-radius 1 "^lao: error: --offset 3: expected a value in \\[0, 1\\.998\\] mm$" -- "$lao" compute "$tmp/ph.nrrd" \
  -o "$tmp/x.nrrd" --radius 2 --offset 3
check1 bad-radius-text 1 "^lao: error: --radius 'ten': expected a number$" -- "$lao" compute "$tmp/ph.nrrd" -o "$tmp/x.nrrd" --radius ten
check1 bad-rays-level 1 "^lao: error: --rays level 7: expected a value in \\[0, 4\\]$" -- "$lao" compute "$tmp/ph.nrrd" -o "$tmp/x.nrrd" \
  --rays octahedron-vertices:7
check1 bad-rays-family 1 "^lao: error: --rays 'cube': expected one of tetrahedron-vertices" -- "$lao" compute "$tmp/ph.nrrd" \
  -o "$tmp/x.nrrd" --rays cube
check1 bad-clip-normal 1 "^lao: error: --clip '0,0,0,0,0,0': expected a normal of length in" -- "$lao" compute "$tmp/ph.nrrd" \
  -o "$tmp/x.nrrd" --clip 0,0,0,0,0,0
check1 bad-clip-mode 1 "^lao: error: --clip-mode 'slab': expected cropped or context$" -- "$lao" compute "$tmp/ph.nrrd" -o "$tmp/x.nrrd" \
  --clip-mode slab
check1 bad-exposure 1 "^lao: error: --exposure 0: expected a value in \\(0, 100\\]$" -- "$lao" render "$tmp/ph.nrrd" -o "$tmp/x.png" \
  --exposure 0
check1 bad-threads 1 "^lao: error: --threads '2\\.5': expected an integer$" -- "$lao" compute "$tmp/ph.nrrd" -o "$tmp/x.nrrd" \
  --threads 2.5
check1 bad-view 1 "^lao: error: --view 'top': expected anterior, posterior" -- "$lao" render "$tmp/ph.nrrd" -o "$tmp/x.png" --view top
check1 given-twice 1 "^lao: error: option --radius given 2 times: expected once$" -- "$lao" compute "$tmp/ph.nrrd" -o "$tmp/x.nrrd" \
  --radius 3 --radius 4
check1 missing-value 1 "^lao: error: option --radius needs a value MM$" -- "$lao" compute "$tmp/ph.nrrd" -o "$tmp/x.nrrd" --radius
check1 vtk-shade-shading 1 "--shading 'lao': --renderer vtk-shade draws VTK's own phong shading only" -- "$lao" \
  render "$tmp/ph.nrrd" -o "$tmp/x.png" --renderer vtk-shade --shading lao
check1 phantom-bad-size 1 "--size '64x64': expected N or WxHxD, each in \\[16, 4096\\] voxels" -- "$lao" phantom -o "$tmp/x.nrrd" --size 64x64
check phantom-slab 0 "wrote" -- "$lao" phantom -o "$tmp/slab.nrrd" --size 40x32x20
check phantom-slab-dims 0 "dimensions: 40 x 32 x 20 voxels" -- "$lao" info "$tmp/slab.nrrd"
check1 phantom-extra 1 "unexpected argument 'extra'" -- "$lao" phantom -o "$tmp/x.nrrd" extra
echo '{"lao": {"offset": 20}}' >"$tmp/params.json"
check1 params-offset 1 "LAOParameters offset \\(mm\\) = 20, expected \\[0, 9\\.99\\]" -- "$lao" compute "$tmp/ph.nrrd" \
  -o "$tmp/x.nrrd" --params "$tmp/params.json"
check compute-clip-repeat 0 "wrote" -- "$lao" compute "$tmp/ph.nrrd" -o "$tmp/light-c.nrrd" --rays octahedron-vertices:0 --radius 6 \
  --clip left:0.2 --clip 0,0,0,0,0,1 --clip-mode context --threads 2
rm -f "$tmp/params.json" "$tmp/light-c.nrrd"
# Broken inputs: exactly one line naming the file and the cause in words (ITK's and Teem's reports with
# --verbose only), exit 1, nothing written.
nrrd() { printf 'NRRD0004\ntype: short\ndimension: %s\nsizes: %s\nencoding: raw\nendian: little\n%s\n' "$2" "$3" "$4" >"$tmp/$1"; }
nrrd zero.nrrd 3 "4 4 0" ""
check1 nrrd-zero-axis 1 "^lao: error: cannot read '.*zero\.nrrd': axis 2 has size 0" -- "$lao" compute "$tmp/zero.nrrd" -o "$tmp/x.nrrd"
nrrd trunc.nrrd 3 "16 16 16" "" && head -c 3391 /dev/zero >>"$tmp/trunc.nrrd"
check1 nrrd-truncated 1 "^lao: error: cannot read '.*trunc\.nrrd': data ends after 3390 of 8192 bytes$" -- \
  "$lao" compute "$tmp/trunc.nrrd" -o "$tmp/x.nrrd"
nrrd missing.nhdr 3 "4 4 4" "data file: nothere.raw"
check1 nhdr-missing-data 1 "^lao: error: cannot read '.*missing\.nhdr': its data file '.*nothere\.raw' cannot be opened" -- \
  "$lao" compute "$tmp/missing.nhdr" -o "$tmp/x.nrrd"
nrrd flat.nrrd 2 "8 8" "" && head -c 128 /dev/zero >>"$tmp/flat.nrrd"
check1 nrrd-2d 1 "^lao: error: '.*flat\.nrrd' is a 2D image \(8 x 8 pixels\): expected a 3D volume" -- \
  "$lao" compute "$tmp/flat.nrrd" -o "$tmp/x.nrrd"
# Thick slices: auto puts linear slices between them (the light follows surfaces between two slices), and
# a light computed that way renders with the same grid; --slice-subdivision 1 keeps the file's grid.
nrrd thick.nrrd 3 "16 16 6" $'spacings: 1 1 3\n' && head -c 3072 /dev/zero >>"$tmp/thick.nrrd"
check info-subdivided 0 "slices subdivided 3x for the LAO light \(3 -> 1 mm" -- "$lao" info "$tmp/thick.nrrd"
check info-subdivided-dims 0 "dimensions: 16 x 16 x 16 voxels" -- "$lao" info "$tmp/thick.nrrd"
check info-not-subdivided 0 "dimensions: 16 x 16 x 6 voxels" -- "$lao" info "$tmp/thick.nrrd" --slice-subdivision 1
check compute-subdivided 0 "wrote" -- "$lao" compute "$tmp/thick.nrrd" -o "$tmp/thick-light.nrrd" --progressive 1 --radius 4
check render-subdivided-light 0 "wrote" -- "$lao" render "$tmp/thick.nrrd" --lao "$tmp/thick-light.nrrd" -o "$tmp/thick.png" \
  --size 16x16
check1 render-light-other-grid 1 "is on another grid than the CT \(16x16x16\): compute it from the same input with the same --slice-subdivision" -- \
  "$lao" render "$tmp/thick.nrrd" --lao "$tmp/thick-light.nrrd" -o "$tmp/thick.png" --size 16x16 --slice-subdivision 1
check1 bad-subdivision 1 "^lao: error: --slice-subdivision 5: expected a value in \\[1, 4\\] or auto$" -- "$lao" info "$tmp/thick.nrrd" --slice-subdivision 5
nrrd four.nrrd 4 "4 4 4 2" "" && head -c 256 /dev/zero >>"$tmp/four.nrrd"
check1 nrrd-4d 1 "^lao: error: '.*four\.nrrd' has 4 dimensions, expected 3$" -- "$lao" compute "$tmp/four.nrrd" -o "$tmp/x.nrrd"
check nrrd-verbose 1 "_nrrdSizeCheck: axis 2 size is zero" -- "$lao" compute "$tmp/zero.nrrd" -o "$tmp/x.nrrd" --verbose
check1 unwritable-output 1 "^lao: error: cannot write '/proc/lao-x\.nrrd': cannot create a file in folder '/proc'" -- \
  "$lao" compute "$tmp/ph.nrrd" -o /proc/lao-x.nrrd --rays octahedron-vertices:0 --progressive 1
head_ct=$(dirname "$0")/../../../shared/data/ct/slicer_ctheadaxial_64
if [ -d "$head_ct" ]; then # a duplicated slice: GDCM's own multi-line report stays quiet
  mkdir "$tmp/dup" && cp "$head_ct"/*.dcm "$tmp/dup/" && cp "$tmp/dup/CTHead10.dcm" "$tmp/dup/CTHead10copy.dcm"
  check1 dicom-duplicate-slice 1 "^lao: error: DICOM series .* 'CTHead10\.dcm' and 'CTHead10copy\.dcm' lie at the same position" -- \
    "$lao" compute "$tmp/dup" -o "$tmp/x.nrrd"
  rm -rf "$tmp/dup"
  # A regular series streams slice by slice (the voxels equal the whole read: DicomSeries.ReadSliceBySlice...).
  check dicom-streamed 0 "reading .*slicer_ctheadaxial_64 slab by slab" -- "$lao" compute "$head_ct" \
    -o "$tmp/l-dicom.nrrd" --lod auto --backend cpu --slice-subdivision 1 --rays octahedron-vertices:0 --verbose
  check dicom-streamed-light 0 "sizes: 3 64 64 93" -- head -c 400 "$tmp/l-dicom.nrrd" # the series: 64 x 64, 93 slices
  rm -f "$tmp/l-dicom.nrrd"
  # convert: the series as a raw NRRD with the same grid and voxels (what ParaView's LAO Light filter reads).
  check convert-dicom 0 "wrote .*head\.nrrd: 64 x 64 x 93 voxels" -- "$lao" convert "$head_ct" -o "$tmp/head.nrrd"
  check convert-same-volume 0 "^same$" -- sh -c "a=\$('$lao' info '$head_ct' 2>/dev/null | grep -E '^(dimensions|spacing|origin|direction| +axis|HU range)' | sed 's/(.*//'); \
    b=\$('$lao' info '$tmp/head.nrrd' 2>/dev/null | grep -E '^(dimensions|spacing|origin|direction| +axis|HU range)' | sed 's/(.*//'); \
    [ -n \"\$a\" ] && [ \"\$a\" = \"\$b\" ] && echo same"
  check convert-raw 0 "^encoding: raw$" -- head -c 600 "$tmp/head.nrrd"
  check1 convert-own-input 1 "^lao: error: output '.*head\.nrrd' is the input: choose another output path$" -- \
    "$lao" convert "$tmp/head.nrrd" -o "$tmp/head.nrrd"
  rm -f "$tmp/head.nrrd"
else
  echo "skip dicom-duplicate-slice, dicom-streamed, convert-*: $head_ct is absent (the shared CT data)"
fi
mkdir "$tmp/damaged" && cp "$(dirname "$0")/../Fuzz/regressions/FuzzDicom/truncated-meta-information.dcm" "$tmp/damaged/"
check1 dicom-damaged-meta 1 "^lao: error: DICOM folder '.*damaged': 'truncated-meta-information\.dcm' is damaged \(element \(0002,0003\)" -- \
  "$lao" info "$tmp/damaged"
rm -rf "$tmp/damaged"
# An element claiming 800 MB in a 2.7 kB file: GDCM would allocate and zero that much per read (fuzz finding).
mkdir "$tmp/claim" && cp "$(dirname "$0")/../Fuzz/regressions/FuzzDicom/huge-element-claim-3.dcm" "$tmp/claim/"
check1 dicom-huge-claim 1 "^lao: error: DICOM folder '.*claim': 'huge-element-claim-3\.dcm' is damaged \(element \(000e,3130\) at byte 888 claims 808464688 bytes, but the file ends at byte 2724\)" -- \
  "$lao" info "$tmp/claim"
rm -rf "$tmp/claim"
# Pixel data claiming 4 GB in a 2.4 kB file: GDCM allocated it, 4 GB and 18-33 s (fuzz finding).
mkdir "$tmp/pixels" && cp "$(dirname "$0")/../Fuzz/regressions/FuzzDicom/pixel-data-huge-claim.dcm" "$tmp/pixels/"
check1 dicom-pixel-claim 1 "^lao: error: DICOM folder '.*pixels': 'pixel-data-huge-claim\.dcm' is damaged \(its pixel data at byte 1396 needs 4261412864 bytes, but the file ends at byte 2467: it is truncated\)" -- \
  "$lao" info "$tmp/pixels"
rm -rf "$tmp/pixels"
# A file with "DICM" at byte 128 that ends in its meta information, given as a volume file (a .nrrd name, or
# none): GDCM asserted on it, a signal instead of a line (fuzz finding).
r=$(dirname "$0")/../Fuzz/regressions/FuzzVolumeFile/dicm-magic-truncated.nrrd
check1 dicm-as-volume 1 "^lao: error: '.*dicm-magic-truncated\.nrrd' is a damaged DICOM file \(it ends at byte 133 inside its file meta information\), not a volume ITK can read$" -- \
  "$lao" info "$r"
cp "$r" "$tmp/noext"
check1 dicm-no-extension 1 "^lao: error: '.*noext' is a damaged DICOM file \(it ends at byte 133" -- "$lao" info "$tmp/noext"
rm -f "$tmp/noext"
rm -f "$tmp"/zero.nrrd "$tmp"/trunc.nrrd "$tmp"/missing.nhdr "$tmp"/flat.nrrd "$tmp"/four.nrrd
# GL failures, forced (LAO_GL_FAULT; LAO_GL_AS_GPU makes engine auto take llvmpipe like a GPU): auto falls
# back to the CPU engine saying why in one line; gl fails with that line, exit 2 (the machine), nothing written.
for fault in no-device:"no headless OpenGL" context:"eglCreateContext failed" shader:"compiling shader .* failed" \
  out-of-memory:"out of GPU memory" texture-size:"exceeds the largest 3D texture"; do
  name=${fault%%:*} why=${fault#*:}
  check "gl-fault-$name-auto" 0 "^lao: the CPU engine: .*$why" -- env LAO_GL_FAULT="$name" LAO_GL_AS_GPU=1 \
    "$lao" compute "$tmp/ph.nrrd" -o "$tmp/light-f.nrrd" --rays octahedron-vertices:0 --radius 6
  check1 "gl-fault-$name-gl" 2 "^lao: error: .*$why" -- env LAO_GL_FAULT="$name" \
    "$lao" compute "$tmp/ph.nrrd" -o "$tmp/x.nrrd" --rays octahedron-vertices:0 --radius 6 --backend gl
done
rm -f "$tmp/light-f.nrrd"
# A packed atlas deeper than the largest 3D texture is split along z (LAO_GL_MAX_3D_TEXTURE lowers the
# limit: 26 slots at most 2 wide and high, 112 texels deep, in 4 textures of 32): the same image.
check phantom-48 0 "wrote" -- "$lao" phantom -o "$tmp/ph48.nrrd" --size 48
check gl-atlas-one 0 "wrote" -- "$lao" render "$tmp/ph48.nrrd" -o "$tmp/a1.png" --lod auto --backend gl --size 48x48
check gl-atlas-split 0 "wrote" -- env LAO_GL_MAX_3D_TEXTURE=32 "$lao" render "$tmp/ph48.nrrd" -o "$tmp/a4.png" \
  --lod auto --backend gl --size 48x48
check gl-atlas-split-same 0 "PSNR inf dB" -- "$lao" compare "$tmp/a1.png" "$tmp/a4.png"
check1 gl-atlas-too-deep 2 "^lao: error: .*packed atlas of 16x16x432 texels exceeds 4 textures of the largest 3D texture \(16 per side\)" -- \
  env LAO_GL_MAX_3D_TEXTURE=16 "$lao" render "$tmp/ph48.nrrd" -o "$tmp/x.png" --lod auto --backend gl --size 48x48
rm -f "$tmp/ph48.nrrd" "$tmp/a1.png" "$tmp/a4.png"
# Memory: a run that would need more than --max-memory is refused from the header, before any work.
check1 max-memory-packed 1 "^lao: error: '.*ph\.nrrd': 32 x 32 x 32 voxels need about 358 MiB for lao render --lod auto read slab by slab \(about 0\.01 bytes a voxel \+ 358 MiB of atlases\), over the limit of 100 MiB \(--max-memory\)$" -- \
  "$lao" render "$tmp/ph.nrrd" -o "$tmp/x.png" --budget 256 --max-memory 100
check1 max-memory 1 "^lao: error: '.*ph\.nrrd': 32 x 32 x 32 voxels need about 2 MiB for lao compute --lod full \(about 64 bytes a voxel\), over the limit of 1 MiB \(--max-memory\)$" -- \
  "$lao" compute "$tmp/ph.nrrd" -o "$tmp/x.nrrd" --max-memory 1
check no-partial-output 0 "^$" -- sh -c "ls -A '$tmp' | grep -E '^x\\.|tmp-' || true"

echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]
