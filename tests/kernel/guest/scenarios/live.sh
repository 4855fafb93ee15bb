# The SocketCAN live tests on a real kernel CAN stack, none skipped: classical,
# extended, RTR, CAN FD over an MTU-72 vcan0, filters, receive timestamps,
# injected error frames; ENOBUFS from a queue that fills (vcan2 under a
# token-bucket qdisc); the UDP kernel-drop test; canplayer on AF_CAN.
. /etc/stiffrt-env
ip link set vcan0 down && ip link set vcan0 mtu 72 && ip link set vcan0 up || exit 10
ip -d link show vcan0 | head -2
# vcan2: vcan's noqueue discipline never gives ENOBUFS; a token bucket that
# holds 2 + 4 frames and drains 10 kbit/s does when it drops on enqueue.
ip link add dev vcan2 type vcan && ip link set vcan2 up || exit 11
tc qdisc replace dev vcan2 root tbf rate 10kbit burst 32 limit 64 || exit 12
tc qdisc show dev vcan2
out=/tmp/live.out
"$STIFFRT_BIN_test_drivers" --gtest_filter='SocketCanLive.*:UdpBus.KernelDrops*:SocketCan*' > $out 2>&1
rc=$?
"$STIFFRT_BIN_test_canutils_interop" --gtest_filter="CanUtilsInterop.CanplayerReplaysOurLines" >> $out 2>&1 || rc=1
cat $out
# The backend's ENOBUFS count against the qdisc's own drop count.
tc -s qdisc show dev vcan2
qdisc_drops=$(tc -s qdisc show dev vcan2 | sed -n 's/.*dropped \([0-9]*\).*/\1/p' | head -1)
enobufs=$(sed -n 's/^enobufs: .*tx_queue_full=\([0-9]*\).*/\1/p' $out)
echo "live: ENOBUFS counted by the backend ${enobufs:-none}, dropped by the qdisc ${qdisc_drops:-none}"
if [ -z "$enobufs" ] || [ "$enobufs" = 0 ] || [ "$enobufs" != "$qdisc_drops" ]; then
  echo "live: want tx_queue_full > 0 and equal to the qdisc's drops"
  rc=1
fi
ran=$(grep -c '^\[       OK \]' $out)
skipped=$(grep -c '^\[  SKIPPED \] [A-Za-z]*\.' $out)
echo "live: $ran passed, $skipped skipped, exit $rc"
[ "$rc" = 0 ] && [ "$skipped" = 0 ] && [ "$ran" -ge 10 ]
