#!/bin/sh
# Runs a command on the environment's X display, else on an Xvfb of its own (xvfb-run). scripts/test-paraview
# runs ctest under one xvfb-run, so the tests share one server: an xvfb-run per test races when tests run
# side by side (a server that is just stopping takes the next one's socket with it).
#
# Xvfb now and then refuses one of several clients that connect at the same moment, as every pvbatch rank
# does (ParaView's rendering capability check): XOpenDisplay from 8 processes at once, 40 times, failed once
# in 320 here, and about one 4-rank run in ten aborts with "bad X server connection". When the failure hits
# ParaView's OpenGL check instead, that check fails on one rank and lao_render.py refuses in one line (ParaView
# 5.11 itself would hang: docs/paraview.md). Such a run (either message, or no end within 90 s where a run
# takes 10) is started again, at most three times, and says so; any other failure is the test's.
run() {
  if [ -n "${DISPLAY:-}" ]; then timeout 90 "$@"; else timeout 90 xvfb-run -a -s "-screen 0 1280x1024x24" "$@"; fi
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
