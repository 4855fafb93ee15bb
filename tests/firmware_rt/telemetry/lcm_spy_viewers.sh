#!/usr/bin/env bash
# lcm-spy's "Undecodable" count when a channel's viewer opens, on the real
# thing (SpyViewerCounts.java says what it checks):
#   lcm_spy_viewers.sh SOURCE_DIR STIFFRT_BIN TYPES_JAR OUT_DIR
# Runs inside scripts/netns-run. Starts Xvfb, then the 4-link demo publishing
# at 1 kHz, then lcm.spy.Spy with the check in one JVM; stops the demo when the
# check is done. Exit 77 (skipped) when Xvfb or java is missing.
set -euo pipefail
src=$1 stiffrt=$2 jar=$3 out=$4
here=$(cd "$(dirname "$0")" && pwd)
for tool in Xvfb java; do
  command -v "$tool" > /dev/null || { echo "lcm_spy_viewers: skip: $tool not found (scripts/install-deps installs it)" >&2; exit 77; }
done
[ -f "$jar" ] || { echo "lcm_spy_viewers: $jar not built" >&2; exit 1; }
mkdir -p "$out"
pids=()
cleanup() { for p in "${pids[@]}"; do kill "$p" 2> /dev/null || true; done; wait 2> /dev/null || true; }
trap cleanup EXIT
xvfb_screen=1600x1000x24  # room for lcm-spy (800x600) and two viewers beside it
. "$here/xvfb_display.sh"

# The demo, with a missed-deadline burst that never faults: a wake-up late by
# the JVM's start on this shared machine must not stop the Cartesian state
# (published only while the loop runs). Its models are found next to it.
cfg=$out/config
rm -rf "$cfg"; mkdir -p "$cfg"
ln -s "$src/config/robots" "$cfg/robots"; ln -s "$src/config/sim" "$cfg/sim"
sed 's/^safety:$/safety:\n  missed_deadline_burst: 100000/' "$src/config/demo_4link_sim.yaml" > "$cfg/demo.yaml"
grep -q "missed_deadline_burst: 100000" "$cfg/demo.yaml" || { echo "lcm_spy_viewers: no safety: section to amend"; exit 1; }
# Long enough for the JVM to start and both viewers to open; stopped below.
"$stiffrt" --config "$cfg/demo.yaml" --seconds 300 > "$out/stiffrt.log" 2>&1 &
pids+=($!)
classpath=/usr/share/java/lcm.jar:$jar
[ -f /usr/share/java/jchart2d.jar ] && classpath=$classpath:/usr/share/java/jchart2d.jar
set +e
timeout 240 java -Djava.net.preferIPv4Stack=true -XX:-OmitStackTraceInFastThrow -Xmx256m -cp "$classpath" \
  "$here/SpyViewerCounts.java" > "$out/check.log" 2>&1
rc=$?
set -e
cat "$out/check.log"
[ $rc -eq 0 ] || exit 1
# lcm-spy prints the stack of what its viewer's drawing caught (ObjectPanel.paintRecurse).
if grep -E "^[[:space:]]+at " "$out/check.log"; then echo "lcm_spy_viewers: a stack trace was printed"; exit 1; fi
