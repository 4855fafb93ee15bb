#!/bin/sh
# The .deb unpacked into a temporary root (dpkg-deb -x): its files are where
# the system expects them, and its programs run from there against its own
# configs and models (found relative to the config file).
set -eu
deb=$1 root=$2
rm -rf "$root"; mkdir -p "$root"
dpkg-deb -x "$deb" "$root"
fail=0
check() { [ -e "$root/$1" ] || { echo "missing: /$1"; fail=1; }; }
for exe in stiffrt stiffrt-sim stiffrt-can stiffrt-analyze stiffrt-lcm-spy; do
  check "usr/bin/$exe"; check "usr/share/man/man1/$exe.1.gz"
done
check lib/systemd/system/stiffrt.service
check lib/systemd/system/stiffrt-openarm@.service
check lib/systemd/network/80-can0.network
check lib/systemd/network/80-can0.link
check etc/stiffrt/robot.yaml
check usr/share/doc/stiffrt/copyright
check usr/share/doc/stiffrt/changelog.Debian.gz
check usr/share/doc/stiffrt/docs/deployment.md
check usr/share/stiffrt/config/robots/kuka_lwr4.urdf
check usr/share/java/stiffrt-lcm.jar
# Exactly the pkg-config files docs/deployment.md lists.
listed=$("$(dirname "$0")/documented_pc_files.sh" "$(dirname "$0")/../../docs/deployment.md")
shipped=$(ls "$root"/usr/lib/*/pkgconfig 2>/dev/null | sed -n 's/\.pc$//p' | sort)
[ -n "$listed" ] && [ "$listed" = "$shipped" ] ||
  { echo "docs/deployment.md lists the .pc files:"; echo "${listed:-(none)}"; echo "the .deb ships:"; echo "$shipped"; fail=1; }
# Not enabled: nothing in the package links the unit into a target.
if find "$root/etc" "$root/lib" -path '*wants*' | grep -q .; then echo "the unit is enabled"; fail=1; fi
# Every path the unit names exists in the package, or is made by systemd.
exec_start=$(sed -n 's/^ExecStart=\([^ ]*\).*/\1/p' "$root/lib/systemd/system/stiffrt.service")
[ "$exec_start" = /usr/bin/stiffrt ] || { echo "ExecStart is $exec_start"; fail=1; }
grep -q -- '--config /etc/stiffrt/robot.yaml' "$root/lib/systemd/system/stiffrt.service" ||
  { echo "the unit does not run /etc/stiffrt/robot.yaml"; fail=1; }
doc=$(sed -n 's#^Documentation=.*file://\([^ ]*\).*#\1#p' "$root/lib/systemd/system/stiffrt.service")
check "${doc#/}"
grep -q '^Documentation=man:stiffrt(1) ' "$root/lib/systemd/system/stiffrt.service" || { echo "no man: reference"; fail=1; }
# The OpenArm unit: one instance per arm bus, each with a packaged config.
for bus in can0 can1; do
  unit_config=$(sed -n 's/^ExecStart=.*--config \([^ ]*\).*/\1/p' "$root/lib/systemd/system/stiffrt-openarm@.service" | sed "s/%i/$bus/")
  check "${unit_config#/}"
done

bin=$root/usr/bin share=$root/usr/share/stiffrt
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
# The runtime, 2 s in lockstep on the in-process simulated 4-link arm.
"$bin/stiffrt" --config "$share/config/demo_4link_sim.yaml" --lockstep --seconds 2 \
  --summary-json "$tmp/summary.json" > "$tmp/run.txt" 2>&1 || { cat "$tmp/run.txt"; echo "stiffrt failed"; fail=1; }
python3 - "$tmp/summary.json" <<'PY' || fail=1
import json, sys
s = json.load(open(sys.argv[1]))
# 2 s at 1 kHz (then the stop ramp); the loop reaches active (after
# loop.activate_after_s) and ends in shutdown, with no fault.
ok = s["ticks"] >= 2000 and s["active_ticks"] > 0 and s["final_mode"] == "active" and s["end_mode"] == "shutdown" and not s["faults"]
print("summary:", s["ticks"], s["final_mode"], s["end_mode"], s["faults"])
sys.exit(0 if ok else 1)
PY
# The site config parses and its model loads; it then needs can0, which the
# test machine does not have: exit 2 naming the bus, not the config.
set +e
"$bin/stiffrt" --config "$root/etc/stiffrt/robot.yaml" --seconds 0.01 > "$tmp/site.txt" 2>&1
rc=$?
set -e
if [ $rc -ne 2 ] || ! grep -q "can0" "$tmp/site.txt"; then
  echo "site config: rc=$rc, expected 2 with a can0 error:"; cat "$tmp/site.txt"; fail=1
fi
# The other programs, on the packaged data.
"$bin/stiffrt-analyze" region --config "$share/config/paper_2link.yaml" --pose A --direction 0,-1 --json \
  > "$tmp/region.json" || { echo "stiffrt-analyze failed"; fail=1; }
python3 -c "import json,sys; r=json.load(open(sys.argv[1])); sys.exit(0 if r['extent_m']['sfe'] > 0 else 1)" \
  "$tmp/region.json" || { echo "stiffrt-analyze output"; fail=1; }
"$bin/stiffrt-can" budget --config "$share/config/sim/kuka_lwr4_joints.yaml" > "$tmp/budget.txt" ||
  { echo "stiffrt-can failed"; fail=1; }
set +e
# stiffrt-sim loads the packaged simulator config and its model and joint map
# (relative to the config), then refuses one --bus for a two-bus joint map.
"$bin/stiffrt-sim" --config "$share/config/sim/paper_4link.yaml" --bus loopback:pkg > "$tmp/sim.txt" 2>&1
rc=$?
set -e
[ $rc -eq 2 ] && grep -q "expected 2" "$tmp/sim.txt" || { echo "stiffrt-sim with one --bus: rc=$rc"; cat "$tmp/sim.txt"; fail=1; }
"$bin/stiffrt-lcm-spy" --help > /dev/null || { echo "stiffrt-lcm-spy --help failed"; fail=1; }
# The launcher's class path: the packaged type jar (found relative to the
# launcher), lcm.jar and jchart2d; lcm-spy's decoding and plotting classes load
# from it (headless: no display needed).
cp=$("$bin/stiffrt-lcm-spy" --classpath) || { echo "stiffrt-lcm-spy --classpath failed"; fail=1; }
echo "$cp" | grep -q "^/usr/share/java/lcm.jar:$root/usr/share/java/stiffrt-lcm.jar:/usr/share/java/jchart2d.jar$" ||
  { echo "class path: $cp"; fail=1; }
java -Djava.awt.headless=true -cp "$cp" "$(dirname "$0")/LoadSpyClasses.java" || { echo "lcm-spy classes"; fail=1; }
# The Python package, when the build made one, imports from the unpacked tree
# with Debian's interpreter (the one it is built for): the extension and the
# Python files (capability_map) are both there.
if [ -f "$root"/usr/lib/python3/dist-packages/stiffrt/__init__.py ]; then
  PYTHONPATH=$root/usr/lib/python3/dist-packages /usr/bin/python3 -c \
    "import stiffrt, stiffrt.maps; assert callable(stiffrt.capability_map) and callable(stiffrt.load_model)" ||
    { echo "import stiffrt failed"; fail=1; }
elif ls "$root"/usr/lib/python3/dist-packages/stiffrt* > /dev/null 2>&1; then
  echo "a stiffrt Python file outside the package directory stiffrt/"; fail=1
fi
[ $fail -eq 0 ] && echo "ok: unpacked $deb runs"
exit $fail
