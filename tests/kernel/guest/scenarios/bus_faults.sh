# Bus faults the kernel produces that the tests on the build machine cannot:
# a socketcan: interface that does not exist is refused at start-up (exit 2,
# naming it).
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
exit $rc_all
