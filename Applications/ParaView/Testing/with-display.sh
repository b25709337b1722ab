#!/bin/sh
# Runs a command on the environment's X display, else on an Xvfb of its own (xvfb-run). scripts/test-paraview
# runs ctest under one xvfb-run, so the tests share one server: an xvfb-run per test races when tests run
# side by side (a server that is just stopping takes the next one's socket with it).
#
# Xvfb now and then fails one of several clients that open windows at the same moment, as every pvbatch rank
# does (ParaView's rendering capability check, then the view): measured here on 4 ranks, about one run in
# ten aborts with "bad X server connection" and one in 24 hangs at that point. That is the X server's, not
# the test's, so such a run (that message, or no end within 90 s where a run takes 10) is started again, at
# most twice, and says so; any other failure is the test's.
run() {
  if [ -n "${DISPLAY:-}" ]; then timeout 90 "$@"; else timeout 90 xvfb-run -a -s "-screen 0 1280x1024x24" "$@"; fi
}
log=$(mktemp)
trap 'rm -f "$log"' EXIT
for attempt in 1 2 3; do
  run "$@" >"$log" 2>&1
  rc=$?
  cat "$log"
  if [ "$rc" -eq 0 ] || [ "$attempt" -eq 3 ]; then
    exit "$rc"
  elif [ "$rc" -eq 124 ]; then
    echo "with-display.sh: no end within 90 s (attempt $attempt); running it again"
  elif grep -q "bad X server connection" "$log"; then
    echo "with-display.sh: the X server refused a connection (attempt $attempt); running it again"
  else
    exit "$rc"
  fi
done
