# Bus faults the kernel produces that the tests on the build machine cannot:
# a socketcan: interface that does not exist is refused at start-up (exit 2,
# naming it); `ip link set vcan0 down` under a running two-process session
# (ENETDOWN on every write, no more replies): the loop faults with a reason
# and ends normally, nothing crashes, and the simulator survives too. Then
# the reconnect as designed (a latched fault ends in shutdown; restart the
# process): `ip link set vcan0 up`, and a restarted stiffrt against the
# simulator that lived through the outage runs fault-free.
. /etc/stiffrt-env
src=$STIFFRT_SOURCE_DIR
rc_all=0
sed -e 's|uri: *"*[^,}]*"*|uri: "socketcan:nosuchcan0"|' "$src/config/sim/paper_4link_joints.yaml" > /tmp/joints.yaml
sed -e 's|^joint_bus_map:.*|joint_bus_map: /tmp/joints.yaml|' -e "s|^  model: robots/|  model: $src/config/robots/|" \
  "$src/config/two_process_4link.yaml" > /tmp/runtime.yaml
grep -n 'uri' /tmp/joints.yaml
"$STIFFRT_BIN_stiffrt" --config /tmp/runtime.yaml --seconds 1 > /tmp/nosuch.out 2>&1
rc=$?
cat /tmp/nosuch.out
if [ "$rc" = 2 ] && grep -q "nosuchcan0" /tmp/nosuch.out; then
  echo "bus_faults: missing interface -> exit 2 naming it: ok"
else
  echo "bus_faults: missing interface -> exit $rc (want 2 and the name)"
  rc_all=1
fi

# vcan0 down mid-run. The emulated loop misses deadlines in bursts: a large
# burst budget keeps that from being the fault this checks.
d=/tmp/down
mkdir -p $d
sed -e "s|model: robots/|model: $src/config/robots/|" -e "s|missed_deadline_burst: 50 |missed_deadline_burst: 100000 |" \
    -e "s|joint_bus_map: sim/|joint_bus_map: $src/config/sim/|" "$src/config/two_process_vcan.yaml" > $d/runtime.yaml
sed -e "s|model: ../robots/|model: $src/config/robots/|" \
    -e "s|joint_map: paper_4link_vcan_joints.yaml|joint_map: $src/config/sim/paper_4link_vcan_joints.yaml|" \
    "$src/config/sim/paper_4link_vcan.yaml" > $d/sim.yaml
timeout 60 "$STIFFRT_BIN_stiffrt_sim" --config $d/sim.yaml --seconds 30 --bus socketcan:vcan0 --bus socketcan:vcan1 \
  > $d/sim.out 2> $d/sim.err &
sim=$!
timeout 60 "$STIFFRT_BIN_stiffrt" --config $d/runtime.yaml --seconds 6 --summary-json $d/summary.json \
  > $d/rt.out 2> $d/rt.err &
rt=$!
# Bounded poll for the loop's status line saying it is active (30 s at most).
n=0
until grep -q ' active' $d/rt.out 2>/dev/null || [ $n -ge 300 ]; do sleep 0.1; n=$((n + 1)); done
grep -q ' active' $d/rt.out || { echo "bus_faults: the loop never went active"; cat $d/rt.out $d/rt.err; rc_all=1; }
ip link set vcan0 down
echo "bus_faults: vcan0 down"
wait $rt
rt_rc=$?
tail -3 $d/rt.out; tail -5 $d/rt.err
reason=$(sed -n 's/^ *"reason": *"\([^"]*\)".*/\1/p' $d/summary.json | head -1)
echo "bus_faults: vcan0 down -> loop exit $rt_rc, first fault: '${reason:-none}'"
# What the emulated machine did to the replies: a robot process that stalls
# delivers its backlog at once (credited up to stale_after_ticks per joint).
excess=$(tr -d ' \n' < $d/summary.json | sed -n 's/.*"feedback_excess_replies_per_joint":\[\([0-9,]*\)\].*/\1/p')
misses=$(sed -n 's/^ *"deadline_misses": *\([0-9]*\).*/\1/p' $d/summary.json | head -1)
echo "bus_faults: vcan0 down run: excess replies per joint [${excess:-?}], loop deadline misses ${misses:-?}; simulator: $(tail -1 $d/sim.out)"
# The act stage faults when every frame to a bus failed for 2 ticks, naming it.
if [ "$rt_rc" -ge 128 ] || [ "$rt_rc" = 124 ] || ! echo "$reason" | grep -q 'bus a (socketcan:vcan0)'; then
  echo "bus_faults: vcan0 down: want the fault naming bus a (socketcan:vcan0) and a normal exit"
  rc_all=1
fi

# Reconnect: vcan0 up again, the same simulator, a new stiffrt.
ip link set vcan0 up
echo "bus_faults: vcan0 up"
if ! kill -0 $sim 2>/dev/null; then
  echo "bus_faults: the simulator did not survive the outage"; cat $d/sim.err; rc_all=1
fi
timeout 60 "$STIFFRT_BIN_stiffrt" --config $d/runtime.yaml --seconds 3 --summary-json $d/restart.json \
  > $d/restart.out 2> $d/restart.err
re_rc=$?
tail -2 $d/restart.out; tail -3 $d/restart.err
re_faults=$(grep -c '"tick":' $d/restart.json 2>/dev/null)
re_mode=$(sed -n 's/^ *"final_mode": *"\([a-z_]*\)".*/\1/p' $d/restart.json)
re_active=$(sed -n 's/^ *"active_ticks": *\([0-9]*\).*/\1/p' $d/restart.json)
echo "bus_faults: restart after up -> exit $re_rc, ${re_faults:-?} faults, final mode '${re_mode:-?}', ${re_active:-?} active ticks"
if [ "$re_rc" != 0 ] || [ "$re_faults" != 0 ] || [ "$re_mode" != active ] || [ "${re_active:-0}" -lt 100 ]; then
  echo "bus_faults: want the restarted loop to run fault-free to its stop, active for >= 100 ticks"
  rc_all=1
fi
kill $sim 2>/dev/null; wait $sim
sim_rc=$?
echo "bus_faults: simulator exit $sim_rc after our SIGTERM (0: it stopped cleanly)"
[ "$sim_rc" -ge 128 ] && [ "$sim_rc" != 143 ] && { echo "bus_faults: the simulator died ($sim_rc)"; rc_all=1; }
exit $rc_all
