#!/bin/sh
# The install tree's site config starts (issue 24 item 4): the
# installed stiffrt runs <prefix>/etc/stiffrt/robot.yaml, its model found
# through the path the install wrote, against the installed stiffrt-sim playing
# its two MIT drives. The config's one bus is can0; this machine has none, so a
# copy next to it (same directory: the model path resolves the same way)
# differs only in that bus, UDP on loopback, and in two safety settings of a
# shared non-RT machine (see below). Runs itself inside scripts/netns-run (a
# private loopback: the ports cannot meet another test's); exit 77 (skipped)
# when no namespace can be made.
#   install_site_config_runs.sh PREFIX SOURCE_DIR WORK_DIR
set -eu
prefix=$1 src=$2 work=$3
if [ -z "${STIFFRT_PRIVATE_NETNS:-}" ]; then
  exec "$src/scripts/netns-run" "$0" "$@"
fi
rm -rf "$work"; mkdir -p "$work"
site=$prefix/etc/stiffrt/robot.yaml
copy=$prefix/etc/stiffrt/robot-udp-test.yaml
trap 'rm -f "$copy"; [ -z "${sim:-}" ] || kill "$sim" 2> /dev/null || true' EXIT
grep -q 'uri: "socketcan:can0"' "$site" || { echo "$site: no socketcan:can0 bus to replace"; exit 1; }
! grep -q '^safety:' "$site" || { echo "$site: has a safety: section; amend this test"; exit 1; }
# The loop's wake-ups are late on a loaded 2-core machine: a missed-deadline
# burst and stale feedback of a late simulator must not fault this start-up check.
sed 's#uri: "socketcan:can0"#uri: "udp://127.0.0.1:21000?remote=127.0.0.1:21001"#' "$site" > "$copy"
printf 'safety:\n  missed_deadline_burst: 100000\n  stale_feedback_ticks: 1000\n' >> "$copy"

# The simulated drives: the installed model, the same drive ids on the other end.
cat > "$work/joints.yaml" <<YAML
tick_rate_hz: 1000
stale_after_ticks: 3
buses:
  - {name: a, uri: "udp://127.0.0.1:21001?remote=127.0.0.1:21000", bitrate_bps: 1000000, host_id: 0}
joints:
  - {name: joint1, bus: a, drive_id: 1, protocol: mit}
  - {name: joint2, bus: a, drive_id: 2, protocol: mit}
YAML
cat > "$work/sim.yaml" <<YAML
model: $prefix/share/stiffrt/config/robots/paper_2link.yaml
joint_map: joints.yaml
initial_q: [0.3, 1.2]
YAML
"$prefix/bin/stiffrt-sim" --config "$work/sim.yaml" --bus "udp://127.0.0.1:21001?remote=127.0.0.1:21000" \
  > "$work/sim.txt" 2>&1 &
sim=$!
set +e
"$prefix/bin/stiffrt" --config "$copy" --seconds 2 --summary-json "$work/summary.json" > "$work/run.txt" 2>&1
rc=$?
set -e
fail=0
[ $rc -eq 0 ] || { echo "installed stiffrt on the installed site config: exit $rc"; cat "$work/run.txt"; fail=1; }
kill -0 "$sim" 2> /dev/null || { echo "stiffrt-sim stopped:"; cat "$work/sim.txt"; fail=1; }
[ $fail -eq 0 ] || exit 1
/usr/bin/python3 - "$work/summary.json" "$copy" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
# Two seconds at 1 kHz and past loop.activate_after_s into active control of
# the simulated arm: the config, its model, its joint map and both drives'
# feedback all worked. A fault after that is printed, not failed on (this test
# is about the install tree): from this start pose 3 of 4 runs here ended
# without one, the fourth faulted on excess (late) UDP replies; from q = 0 or
# (0.17, 1.9) rad joint 2 passed its 6 rad/s limit within 25 ms of activation
# (the site's Kc on this light arm; the config says to set your own).
print("summary:", s["ticks"], "ticks,", s["active_ticks"], "active,", s["final_mode"], "->", s["end_mode"],
      "faults", s["faults"])
ok = s["ticks"] >= 2000 and s["active_ticks"] > 0 and s["end_mode"] == "shutdown"
sys.exit(0 if ok else 1)
PY
echo "ok: $prefix/bin/stiffrt ran $site (its bus on UDP) against $prefix/bin/stiffrt-sim"
