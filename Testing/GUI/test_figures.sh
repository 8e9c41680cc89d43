#!/bin/sh
# The README figure script still runs and writes its three pictures (small phantom).
# Usage: test_figures.sh PVPYTHON SCRIPT MODULE_DIR OUT_DIR ; exit 77 (skip) without Xvfb.
set -u
pvpython=$1; script=$2; moddir=$3; out=$4
if ! command -v xvfb-run >/dev/null 2>&1 || ! xvfb-run -a true >/dev/null 2>&1; then
  echo "SKIPPED: no X server can be started here (xvfb-run); ParaView's render views need one"
  exit 77
fi
rm -rf "$out"
# An X server that fails to start (xvfb-run -a can race with a server still shutting down, e.g.
# the probe's above) is retried once; any other failure fails the test, with its output.
log=$(mktemp)
for attempt in 1 2; do
  if PYTHONPATH=$moddir xvfb-run -a -s "-screen 0 1280x1024x24" "$pvpython" "$script" "$out" 40 >"$log" 2>&1; then
    cat "$log"; rm -f "$log"; break
  fi
  cat "$log"
  if [ "$attempt" = 1 ] && grep -qiE "Xvfb failed to start|bad X server connection|cannot open display|could not connect to display" "$log"; then
    echo "the X server did not start: trying once more"; sleep 2; continue
  fi
  rm -f "$log"; exit 1
done
for f in stair_step_surface tet_cutaway scaled_jacobian; do
  size=$(stat -c %s "$out/$f.png" 2>/dev/null || echo 0)
  [ "$size" -gt 10000 ] || { echo "FAIL: $out/$f.png missing or tiny ($size bytes)"; exit 1; }
  echo "ok   $f.png ($size bytes)"
done
