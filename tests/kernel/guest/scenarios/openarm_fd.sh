# The OpenArm v1.0 configuration over a CAN FD vcan (MTU 72) in the kernel's
# own CAN stack, stiffrt-sim emulating the seven Damiao motors in one process:
#  1. stiffrt-can probe against it: healthy (exit 0, "no problems found"),
#     then with the motors set up wrongly (exit 1, the problems named);
#  2. the loop (config/two_process_openarm_vcan.yaml, 100 Hz) as a second
#     process: start-up verification over the vcan, FD commands with BRS, no
#     fault; candump -L records the session from outside (the -l log format);
#  3. the capture has FD lines (##), is decoded by stiffrt-can and replayed
#     through the runtime with --compare.
. /etc/stiffrt-env
src=$STIFFRT_SOURCE_DIR
rc_all=0
ip link add dev vcanfd0 type vcan && ip link set vcanfd0 mtu 72 up || { echo "openarm_fd: no FD vcan"; exit 1; }
uri='socketcan:vcanfd0?fd=1&brs=1'
d=/tmp/openarm
mkdir -p $d
sed -e "s|socketcan:vcan0|socketcan:vcanfd0|" "$src/config/sim/openarm_v1_vcan_joints.yaml" > $d/joints.yaml
sed -e "s|model: ../robots/|model: $src/config/robots/|" -e "s|joint_map: openarm_v1_vcan_joints.yaml|joint_map: $d/joints.yaml|" \
  "$src/config/sim/openarm_v1_vcan.yaml" > $d/sim.yaml
sed -e "s|model: robots/|model: $src/config/robots/|" -e "s|joint_bus_map: sim/openarm_v1_vcan_joints.yaml|joint_bus_map: $d/joints.yaml|" \
  "$src/config/two_process_openarm_vcan.yaml" > $d/runtime.yaml
# A set-up with mistakes: joint 6 a DM4310_48V, joints 4/5 with each other's ids, joint 7 silent.
{ cat $d/sim.yaml; } | sed -e 's|^drive: .*|drive:\n  watchdog_ticks: 20\n  damiao:\n    - {joint: 6, motor: DM4310_48V}\n    - {joint: 4, esc_id: 5, mst_id: 0x15}\n    - {joint: 5, esc_id: 4, mst_id: 0x14}\n    - {joint: 7, silent: true}|' > $d/sim_bad.yaml

# Start a simulator and wait for its start line (the bus is open then).
start_sim() {
  timeout 120 "$STIFFRT_BIN_stiffrt_sim" --config "$1" --seconds "$2" --bus "$uri" > $d/sim.out 2> $d/sim.err &
  sim=$!
  for i in $(seq 1 200); do grep -q '^stiffrt-sim: ' $d/sim.out 2>/dev/null && return 0; sleep 0.05; done
  echo "openarm_fd: stiffrt-sim did not start"; cat $d/sim.err; return 1
}

for setup in sim sim_bad; do
  start_sim $d/$setup.yaml 30 || rc_all=1
  "$STIFFRT_BIN_stiffrt_can" probe --config $d/joints.yaml > $d/probe_$setup.txt 2>&1
  r=$?
  kill $sim; wait $sim
  cat $d/probe_$setup.txt
  echo "openarm_fd: probe ($setup) exit $r"
  if [ $setup = sim ]; then
    [ $r = 0 ] && grep -q '^no problems found' $d/probe_$setup.txt || rc_all=1
  else
    [ $r = 1 ] || rc_all=1
    for want in "(motor: DM4310_48V?)" "joint 4 joint4 (DM4340) and joint 5 joint5 (DM4310): each answers as the other's" \
                "joint 7 joint7 (DM4310): no answer from ESC id 0x07"; do
      grep -qF "$want" $d/probe_$setup.txt || { echo "openarm_fd: probe misses: $want"; rc_all=1; }
    done
  fi
done

# The loop and the simulator as two processes, candump recording.
candump -L -r 8388608 vcanfd0 > $d/capture.log &
dump=$!
start_sim $d/sim.yaml 40 || rc_all=1
timeout 90 "$STIFFRT_BIN_stiffrt" --config $d/runtime.yaml --seconds 5 --summary-json $d/summary.json \
  --record-can $d/own.candump > $d/rt.out 2> $d/rt.err
rt=$?
kill $sim; wait $sim
kill $dump; wait $dump
echo "openarm_fd: loop exit $rt; capture $(grep -c '^(' $d/capture.log) lines, $(grep -c '##' $d/capture.log) CAN FD"
tail -5 $d/rt.err
[ "$rt" = 0 ] || rc_all=1
grep -q '"faults": \[\]' $d/summary.json || { echo "openarm_fd: the run faulted"; grep -A3 '"faults"' $d/summary.json; rc_all=1; }
[ "$(grep -c '##' $d/capture.log)" -gt 100 ] || { echo "openarm_fd: too few FD frames in the capture"; rc_all=1; }
# Decoded into joint values, status names and temperatures.
"$STIFFRT_BIN_stiffrt_can" decode $d/capture.log --config $d/joints.yaml > $d/decoded.csv 2> $d/decode.err
r=$?
tail -1 $d/decode.err
grep -q ',feedback,.*,enabled,fd,' $d/decoded.csv || { echo "openarm_fd: no decoded FD feedback with status enabled"; rc_all=1; }
grep -q ',register_value,' $d/decoded.csv || { echo "openarm_fd: no decoded register reply"; rc_all=1; }
[ $r = 0 ] || rc_all=1
# The replays: the loop's own record bit-exact, the outside capture within two ticks' change.
for log in own.candump capture.log; do
  tol=""
  [ "$log" = capture.log ] && tol="--torque-tolerance-ticks 2"
  "$STIFFRT_BIN_stiffrt" replay --config $d/runtime.yaml --log $d/$log --compare $tol > $d/replay.out 2>&1
  r=$?
  if [ "$log" = capture.log ]; then grep -E "tolerance|divergence|compare:" $d/replay.out; fi
  tail -4 $d/replay.out
  echo "openarm_fd: replay of $log exit $r"
  [ "$r" = 0 ] || rc_all=1
done
exit $rc_all
