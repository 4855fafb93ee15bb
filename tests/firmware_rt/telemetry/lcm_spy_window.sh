#!/usr/bin/env bash
# lcm-spy in a real X window (Xvfb), watching a running stiffrt:
#   lcm_spy_window.sh SOURCE_DIR STIFFRT_BIN TYPES_JAR TYPE_COUNT OUT_DIR
# Runs inside scripts/netns-run (a private network namespace: LCM's udpm
# multicast stays on its loopback). Starts Xvfb, then scripts/lcm-spy with the
# type jar, then 3 s of the 4-link demo publishing at 1 kHz. Checks that
#   - lcm-spy found every stiffrt LCM type in the jar (TYPE_COUNT of them),
#   - its main window "LCM Spy" is mapped on the X display,
#   - it is still running after the demo's traffic (no exception killed it),
#   - it printed no Java exception.
# Leaves a screenshot (xwd) in OUT_DIR for a human to look at.
# Exit 77 (skipped) when Xvfb, xwininfo or java is missing.
set -euo pipefail
src=$1 stiffrt=$2 jar=$3 types=$4 out=$5
for tool in Xvfb xwininfo java; do
  command -v "$tool" > /dev/null || { echo "lcm_spy_window: skip: $tool not found (scripts/install-deps installs it)" >&2; exit 77; }
done
[ -f "$jar" ] || { echo "lcm_spy_window: $jar not built" >&2; exit 1; }
mkdir -p "$out"
pids=()
cleanup() { for p in "${pids[@]}"; do kill "$p" 2> /dev/null || true; done; wait 2> /dev/null || true; }
trap cleanup EXIT

. "$(dirname "$0")/xvfb_display.sh"

STIFFRT_LCM_JAR=$jar "$src/scripts/lcm-spy" > "$out/spy.log" 2>&1 &
spy=$!
pids+=("$spy")
mapped=0
for _ in $(seq 1 300); do  # at most 30 s for the JVM to map its window
  if xwininfo -root -tree 2> /dev/null | grep -q '"LCM Spy"'; then mapped=1; break; fi
  kill -0 "$spy" 2> /dev/null || break
  sleep 0.1
done
fail=0
[ "$mapped" = 1 ] || { echo "lcm_spy_window: no window named 'LCM Spy' on $DISPLAY"; fail=1; }
grep -q "Found $types LCM types" "$out/spy.log" || { echo "lcm_spy_window: expected 'Found $types LCM types'"; fail=1; }

"$stiffrt" --config "$src/config/demo_4link_sim.yaml" --seconds 3 > "$out/stiffrt.log" 2>&1 ||
  { echo "lcm_spy_window: stiffrt failed"; tail -5 "$out/stiffrt.log"; fail=1; }
command -v xwd > /dev/null && xwd -root -silent > "$out/lcm-spy.xwd" || true

kill -0 "$spy" 2> /dev/null || { echo "lcm_spy_window: lcm-spy exited during the traffic"; fail=1; }
if grep -E "Exception|Error:" "$out/spy.log"; then echo "lcm_spy_window: lcm-spy printed an exception"; fail=1; fi
if [ "$fail" != 0 ]; then echo "--- lcm-spy output"; cat "$out/spy.log"; exit 1; fi
echo "lcm_spy_window: 'LCM Spy' mapped on $DISPLAY, $types types found, alive after the demo's traffic; screenshot $out/lcm-spy.xwd"
