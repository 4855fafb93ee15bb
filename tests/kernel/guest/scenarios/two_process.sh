# stiffrt-sim and stiffrt as two processes over vcan0/vcan1 (socketcan: URIs,
# config/two_process_vcan.yaml at 250 Hz): the UDP two-process tests' checks
# (no fault, the stiffness holds as springs in series; a killed simulator
# faults the loop within the stale budget), then a session recorded by
# candump from outside and replayed with its safety checks and --compare.
. /etc/stiffrt-env
src=$STIFFRT_SOURCE_DIR
rc_all=0
STIFFRT_TWO_PROCESS_BUSES=socketcan "$STIFFRT_BIN_test_two_process" --gtest_filter="TwoProcessTest.*" || rc_all=1

# The outside capture: candump records while the two processes run.
d=/tmp/session
mkdir -p $d
sed -e "s|model: robots/|model: $src/config/robots/|" \
    -e "s|joint_bus_map: sim/|joint_bus_map: $src/config/sim/|" "$src/config/two_process_vcan.yaml" > $d/runtime.yaml
sed -e "s|model: ../robots/|model: $src/config/robots/|" \
    -e "s|joint_map: paper_4link_vcan_joints.yaml|joint_map: $src/config/sim/paper_4link_vcan_joints.yaml|" \
    "$src/config/sim/paper_4link_vcan.yaml" > $d/sim.yaml
candump -L -r 8388608 vcan0 vcan1 > $d/capture.log &
dump=$!
timeout 60 "$STIFFRT_BIN_stiffrt_sim" --config $d/sim.yaml --seconds 30 --bus socketcan:vcan0 --bus socketcan:vcan1 \
  > $d/sim.out 2> $d/sim.err &
sim=$!
timeout 60 "$STIFFRT_BIN_stiffrt" --config $d/runtime.yaml --seconds 3 --summary-json $d/summary.json \
  --record-can $d/own.candump > $d/rt.out 2> $d/rt.err
rt=$?
kill $sim; wait $sim
kill $dump; wait $dump
echo "two_process: loop exit $rt; capture $(grep -c '^(' $d/capture.log) frames, own record $(grep -c '^(' $d/own.candump)"
tail -3 $d/rt.err
[ "$rt" = 0 ] || rc_all=1
echo "--- replay of the loop's own record (bit-exact expected)"
"$STIFFRT_BIN_stiffrt" replay --config $d/runtime.yaml --log $d/own.candump --compare || rc_all=1
echo "--- replay of candump's capture (kernel timestamps)"
"$STIFFRT_BIN_stiffrt" replay --config $d/runtime.yaml --log $d/capture.log --compare --torque-tolerance-Nm 0.05
cap_rc=$?
echo "two_process: replay of the outside capture exit $cap_rc"
[ "$cap_rc" = 0 ] || rc_all=1
exit $rc_all
