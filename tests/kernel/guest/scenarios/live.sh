# The SocketCAN live tests on a real kernel CAN stack, none skipped: classical,
# extended, RTR, CAN FD over an MTU-72 vcan0, filters, receive timestamps,
# injected error frames; the UDP kernel-drop test; canplayer on AF_CAN.
. /etc/stiffrt-env
ip link set vcan0 down && ip link set vcan0 mtu 72 && ip link set vcan0 up || exit 10
ip -d link show vcan0 | head -2
out=/tmp/live.out
"$STIFFRT_BIN_test_drivers" --gtest_filter='SocketCanLive.*:UdpBus.KernelDrops*:SocketCan*' > $out 2>&1
rc=$?
"$STIFFRT_BIN_test_canutils_interop" --gtest_filter="CanUtilsInterop.CanplayerReplaysOurLines" >> $out 2>&1 || rc=1
cat $out
ran=$(grep -c '^\[       OK \]' $out)
skipped=$(grep -c '^\[  SKIPPED \] [A-Za-z]*\.' $out)
echo "live: $ran passed, $skipped skipped, exit $rc"
[ "$rc" = 0 ] && [ "$skipped" = 0 ] && [ "$ran" -ge 9 ]
