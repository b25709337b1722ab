#!/bin/sh
# Runs a command on the environment's X display, else on an Xvfb of its own (xvfb-run). scripts/test-paraview
# runs ctest under one xvfb-run, so the tests share one server: an xvfb-run per test races when tests run
# side by side (a server that is just stopping takes the next one's socket with it).
#
# -noreset, here and in scripts/test-paraview: by default Xvfb resets when its last client leaves and drops
# the connections that arrive meanwhile. With ranks and tests opening and closing windows side by side that
# was measured here: XOpenDisplay from 8 processes at once, 60 times, failed 8 times in 480 ("Connection
# reset by peer"), and 0 times in 960 with -noreset. A failure in ParaView's OpenGL check made ParaView 5.11
# hang (docs/paraview.md), which lao_render.py now refuses in one line. As a last guard a run that still
# meets one of those ("bad X server connection", "OpenGL check failed", or no end within 90 s where a run
# takes 10) is started again, at most three times, and says so; any other failure is the test's.
run() {
  if [ -n "${DISPLAY:-}" ]; then timeout 90 "$@"; else timeout 90 xvfb-run -a -s "-screen 0 1280x1024x24 -noreset" "$@"; fi
}
log=$(mktemp)
trap 'rm -f "$log"' EXIT
for attempt in 1 2 3 4; do
  run "$@" >"$log" 2>&1
  rc=$?
  cat "$log"
  if [ "$rc" -eq 0 ] || [ "$attempt" -eq 4 ]; then
    exit "$rc"
  elif [ "$rc" -eq 124 ]; then
    echo "with-display.sh: no end within 90 s (attempt $attempt); running it again"
  elif grep -q "bad X server connection\|OpenGL check failed" "$log"; then
    echo "with-display.sh: the X server refused a connection (attempt $attempt); running it again"
  else
    exit "$rc"
  fi
done
