# Sourced by the lcm-spy window tests: starts Xvfb on a display number of its
# own (Xvfb writes the one it took to fd 3), appends its pid to the caller's
# `pids` array and exports DISPLAY. Needs $out (a directory for its log);
# $xvfb_screen, if set, is the screen's WIDTHxHEIGHTxDEPTH (default 1024x768x24).
: > "$out/display"
Xvfb -displayfd 3 -screen 0 "${xvfb_screen:-1024x768x24}" -nolisten tcp 3> "$out/display" > "$out/xvfb.log" 2>&1 &
pids+=($!)
display=""
for _ in $(seq 1 100); do  # at most 10 s for Xvfb to say its display
  display=$(tr -dc '0-9' < "$out/display")
  [ -n "$display" ] && break
  sleep 0.1
done
[ -n "$display" ] || { echo "Xvfb did not start"; cat "$out/xvfb.log"; exit 1; }
export DISPLAY=":$display"
