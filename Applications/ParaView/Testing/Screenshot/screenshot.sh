#!/usr/bin/env bash
# The ParaView GUI with the plugin: a CT opened, LAO Light applied from Filters -> LAO, its output shown as
# "LAO Volume" from the front (+Y, LPS) (docs/images/paraview-lao-light.png). ParaView's own event playback drives the
# GUI (--test-script, no Python); Xvfb's frame buffer file is the screenshot.
#   Applications/ParaView/Testing/Screenshot/screenshot.sh CT.nrrd OUT.png   (after scripts/test-paraview)
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../../../.." && pwd)
input=$(realpath "$1")
out=$(realpath -m "$2")
tmp=$(mktemp -d)
trap 'kill $(jobs -p) 2>/dev/null || true; rm -rf "$tmp"' EXIT
mkdir -p "$tmp/home/.config/ParaView" "$tmp/run" && chmod 700 "$tmp/run"
# A fresh user: no welcome dialog, the window as large as the screen.
printf '[General]\nGeneralSettings.ShowWelcomeDialog=false\n' >"$tmp/home/.config/ParaView/ParaView5.11.0.ini"
display=:$((90 + RANDOM % 100))
Xvfb "$display" -screen 0 1280x860x24 -fbdir "$tmp" >/dev/null 2>&1 &
sleep 2
HOME=$tmp/home XDG_RUNTIME_DIR=$tmp/run DISPLAY=$display \
  PV_PLUGIN_PATH=$root/build-paraview/lib/paraview-plugins/LAOParaView \
  paraview --data="$input" --test-script="$here/lao-light-events.xml" >"$tmp/paraview.log" 2>&1 &
sleep 45 # the reader, the filter and the first frame on llvmpipe
python3 "$here/xwd2png.py" "$tmp/Xvfb_screen0" "$out" 1152 762
echo "wrote $out"
