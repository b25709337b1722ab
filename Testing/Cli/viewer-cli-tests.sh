#!/usr/bin/env bash
# lao-viewer's command line: the same option declarations as lao's (the field table's rows), one clear
# error line for a bad value before any window opens (no X server needed), exit 1.
# Usage: viewer-cli-tests.sh <path to lao-viewer> <path to lao>
set -u
viewer=$1
lao=$2
pass=0
fail=0
check1() { # check1 NAME EXPECTED_STATUS REGEX -- command...: exit status, one line of output matching REGEX
  local name=$1 want=$2 regex=$3 out status
  shift 4
  out=$("$@" 2>&1)
  status=$?
  if [ "$status" -ne "$want" ] || [ "$(wc -l <<<"$out")" -ne 1 ] || ! grep -Eq -- "$regex" <<<"$out"; then
    echo "FAIL $name: exit $status (expected $want), output: $out"
    fail=$((fail + 1))
  else
    echo "ok   $name"
    pass=$((pass + 1))
  fi
}
check1 bad-budget 1 "^lao-viewer: error: --budget 0: expected a value in \[1, 1048576\] MB$" -- "$viewer" --budget 0
check1 bad-offset 1 "^lao-viewer: error: --offset 20: expected a value in \[0, 9\.99\] mm$" -- "$viewer" --offset 20
check1 light-lod-rule 1 "^lao-viewer: error: Settings lightLOD = 0\.5, expected off unless multiresolution is auto" -- \
  "$viewer" --light-lod 0.5
check1 bad-shading 1 "^lao-viewer: error: --shading 'flat': expected none, lao, phong or lao\+phong$" -- \
  "$viewer" --shading flat
check1 unknown-option 1 "^lao-viewer: error: unknown option '--radious' \(see lao-viewer --help\)$" -- "$viewer" --radious 3
check1 small-size 1 "^lao-viewer: error: --size '8x8': expected WxH, each at least 16$" -- "$viewer" --size 8x8
# One declaration: each option both programs offer has the same help text in both.
vh=$("$viewer" --help) lh=$("$lao" render --help)
for opt in --radius --offset --clip-mode --lod --budget --light-lod --backend --slice-subdivision --shading \
  --step --exposure --no-emission --light-read --no-jitter; do
  v=$(awk -v o="  $opt " 'index($0, o) == 1 {p = 1; print; next} p && /^    / {print; next} {p = 0}' <<<"$vh")
  l=$(awk -v o="  $opt " 'index($0, o) == 1 {p = 1; print; next} p && /^    / {print; next} {p = 0}' <<<"$lh")
  if [ -n "$v" ] && [ "$v" = "$l" ]; then
    echo "ok   same-help $opt"
    pass=$((pass + 1))
  else
    echo "FAIL same-help $opt: viewer '$v' vs lao '$l'"
    fail=$((fail + 1))
  fi
done
# The CLI's own: the projection (the viewer's 3D view has its own camera).
if grep -q -- "--projection" <<<"$vh"; then
  echo "FAIL no-projection: lao-viewer offers --projection"
  fail=$((fail + 1))
fi
echo "viewer CLI: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
