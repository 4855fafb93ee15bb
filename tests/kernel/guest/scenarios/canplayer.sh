# can-utils on the real bus: canplayer plays a golden session (buses a, b)
# into vcan0/vcan1 at its recorded timing while candump records both; our
# reader and decoder then make of the capture exactly what they make of the
# golden log: the same frames in the same order on each bus, the same joint
# values (only the timestamps differ: the capture has the kernel's).
. /etc/stiffrt-env
src=$STIFFRT_SOURCE_DIR
golden=$src/tests/data/golden/paper_4link_push
frames=$(grep -c '^(' "$golden.candump")
# -r: a receive buffer large enough that the emulated reader drops nothing.
timeout 120 candump -L -r 8388608 -n "$frames" vcan0 vcan1 > /tmp/capture.log &
dump=$!
sleep 1  # let candump bind before the first frame (a start-up wait, not a timing assertion)
timeout 120 canplayer -I "$golden.candump" vcan0=a vcan1=b || { echo "canplayer failed"; exit 1; }
wait $dump || { echo "candump did not see all $frames frames: $(grep -c . /tmp/capture.log)"; exit 1; }
echo "canplayer: $frames frames played, $(grep -c '^(' /tmp/capture.log) captured"
# Back to the golden names, then through our tools.
sed -e 's/ vcan0 / a /' -e 's/ vcan1 / b /' /tmp/capture.log > /tmp/capture_ab.log
"$STIFFRT_BIN_stiffrt_can" decode /tmp/capture_ab.log --config "$src/config/sim/paper_4link_joints.yaml" \
  2>/tmp/cap.err | cut -d, -f2- > /tmp/capture.csv || { cat /tmp/cap.err; exit 1; }
"$STIFFRT_BIN_stiffrt_can" decode "$golden.candump" --config "$src/config/sim/paper_4link_joints.yaml" \
  2>/tmp/gold.err | cut -d, -f2- > /tmp/golden.csv || { cat /tmp/gold.err; exit 1; }
cat /tmp/cap.err /tmp/gold.err
# candump reads vcan0 and vcan1 through one socket each: the order within a
# bus is the bus's, the interleaving of the two is not. Compare bus by bus.
for bus in a b; do
  grep "^$bus," /tmp/golden.csv > /tmp/golden_$bus.csv
  grep "^$bus," /tmp/capture.csv > /tmp/capture_$bus.csv
  rows=$(wc -l < /tmp/golden_$bus.csv)
  if [ "$rows" -lt 1000 ] || ! cmp -s /tmp/capture_$bus.csv /tmp/golden_$bus.csv; then
    echo "canplayer: bus $bus: decoded capture differs from the decoded golden log ($rows rows):"
    diff /tmp/golden_$bus.csv /tmp/capture_$bus.csv | head -20
    exit 1
  fi
  echo "canplayer: bus $bus: $rows decoded rows identical, in order"
done
