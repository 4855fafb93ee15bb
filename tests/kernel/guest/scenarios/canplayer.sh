# can-utils on the real bus: canplayer plays a golden session (buses a, b)
# into vcan0/vcan1 at its recorded timing while candump records both; our
# reader and decoder then make of the capture exactly what they make of the
# golden log: the same frames in the same order, the same joint values (only
# the timestamps differ: the capture has the kernel's).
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
rows=$(wc -l < /tmp/golden.csv)
if ! cmp -s /tmp/capture.csv /tmp/golden.csv; then
  echo "canplayer: decoded capture differs from the decoded golden log:"
  diff /tmp/golden.csv /tmp/capture.csv | head -20
  exit 1
fi
echo "canplayer: $rows decoded rows identical"
