#!/bin/sh
# cmake --install of the build tree into a fresh prefix; the layout a
# consumer relies on is there.
set -eu
build=$1 prefix=$2
rm -rf "$prefix"
cmake --install "$build" --prefix "$prefix" > "$prefix.log" 2>&1 || { cat "$prefix.log"; exit 1; }
fail=0
for f in bin/stiffrt bin/stiffrt-sim bin/stiffrt-can bin/stiffrt-analyze bin/stiffrt-lcm-spy \
         include/stiffrt/core/feasibility/sfe.hpp include/stiffrt/drivers/buses/can_bus.hpp \
         include/stiffrt/sim_bus/simulator.hpp include/stiffrt/firmware_rt/tick/runtime.hpp \
         include/stiffrt/sim_link/simulated_link.hpp include/stiffrt/replay/replay.hpp include/stiffrt/error.hpp \
         include/stiffrt_lcm/joint_state.hpp share/stiffrt/lcmtypes/joint_state.lcm \
         share/java/stiffrt-lcm.jar share/stiffrt/config/demo_4link_sim.yaml \
         share/stiffrt/config/robots/kuka_lwr4.urdf; do
  [ -e "$prefix/$f" ] || { echo "missing in the install tree: $f"; fail=1; }
done
# The include paths of before the layout by concern: every one still there,
# as a forwarding header that compiles and says where the header went.
moved=$(dirname "$0")/../../cmake/packaging/deprecated_headers.txt
grep '^stiffrt/' "$moved" | while read -r old new; do
  [ -f "$prefix/include/$old" ] || { echo "missing forwarding header: include/$old"; echo x >> "$prefix.fail"; }
done
[ ! -f "$prefix.fail" ] || { rm -f "$prefix.fail"; fail=1; }
printf '#include <stiffrt/core/sfe.hpp>\n#include <stiffrt/firmware_rt/watchdog.hpp>\nint main() { return 0; }\n' > "$prefix.old_include.cpp"
if ! c++ -std=c++20 -fsyntax-only -I"$prefix/include" $(pkg-config --cflags eigen3) "$prefix.old_include.cpp" 2> "$prefix.old_include.err"; then
  echo "an old include path does not compile:"; cat "$prefix.old_include.err"; fail=1
elif ! grep -q "stiffrt/core/sfe.hpp> is deprecated: include <stiffrt/core/feasibility/sfe.hpp>" "$prefix.old_include.err"; then
  echo "no deprecation note for an old include path:"; cat "$prefix.old_include.err"; fail=1
fi
# The library directory: lib/ or Debian's lib/<multiarch>/.
libdir=$(dirname "$(ls "$prefix"/lib/libstiffrt_core.* "$prefix"/lib/*/libstiffrt_core.* 2>/dev/null | head -n1)")
for f in cmake/stiffrt/stiffrtConfig.cmake cmake/stiffrt/stiffrtConfigVersion.cmake cmake/stiffrt/stiffrtTargets.cmake; do
  [ -e "$libdir/$f" ] || { echo "missing in the install tree: $libdir/$f"; fail=1; }
done
for pc in stiffrt-core stiffrt-drivers stiffrt-sim-bus stiffrt-firmware-rt stiffrt-sim-link; do
  ls "$prefix"/lib*/pkgconfig/$pc.pc "$prefix"/lib/*/pkgconfig/$pc.pc 2>/dev/null | grep -q . ||
    { echo "missing in the install tree: $pc.pc"; fail=1; }
done
# Nothing may land outside the prefix (the system files follow it).
if grep -v "^-- Up-to-date: $prefix\|^-- Installing: $prefix\|^-- Install configuration" "$prefix.log" | grep -q .; then
  echo "install wrote outside $prefix:"; grep -v "$prefix" "$prefix.log"; fail=1
fi
[ -f "$prefix/lib/systemd/system/stiffrt.service" ] || { echo "unit not under the prefix"; fail=1; }
# The installed unit and site config follow the prefix: the unit runs this
# prefix's program on this prefix's config, and the config's model resolves
# (the runtime gets past the config to the bus this machine lacks: exit 2
# naming can0, not the model).
unit=$prefix/lib/systemd/system/stiffrt.service
grep -q "^ExecStart=$prefix/bin/stiffrt --config $prefix/etc/stiffrt/robot.yaml " "$unit" ||
  { echo "the installed unit does not run $prefix/bin/stiffrt on $prefix/etc/stiffrt/robot.yaml:"; grep ExecStart "$unit"; fail=1; }
set +e
"$prefix/bin/stiffrt" --config "$prefix/etc/stiffrt/robot.yaml" --seconds 0.01 > "$prefix.site.txt" 2>&1
rc=$?
set -e
if [ $rc -ne 2 ] || ! grep -q "can0" "$prefix.site.txt" || grep -q "robot.model" "$prefix.site.txt"; then
  echo "installed site config: rc=$rc, expected 2 with a can0 error:"; cat "$prefix.site.txt"; fail=1
fi
# pkg-config files: a clean prefix, no path through .. in their flags (Debian's
# urdfdom.pc gives .../pkgconfig/../../..: not required, cmake/stiffrt_install.cmake), and exactly the ones
# docs/deployment.md lists in its package table.
docs=$(dirname "$0")/../../docs/deployment.md
pcdir=$(dirname "$(ls "$prefix"/lib/pkgconfig/*.pc "$prefix"/lib/*/pkgconfig/*.pc 2>/dev/null | head -n1)")
for pc in "$pcdir"/*.pc; do
  grep -qx "prefix=$prefix" "$pc" || { echo "$pc: prefix is not $prefix:"; grep '^prefix=' "$pc"; fail=1; }
  cflags=$(PKG_CONFIG_PATH=$pcdir pkg-config --cflags-only-I "$(basename "$pc" .pc)" 2>&1) || true
  case " $cflags " in
    *" -I$prefix/include "*) ;;
    *) echo "$pc: --cflags-only-I gives '$cflags', not -I$prefix/include"; fail=1 ;;
  esac
  flags=$(PKG_CONFIG_PATH=$pcdir pkg-config --cflags --libs "$(basename "$pc" .pc)" 2>&1) || true
  case "$flags" in *..*) echo "$pc: an unclean path in '$flags'"; fail=1 ;; esac
done
listed=$("$(dirname "$0")/documented_pc_files.sh" "$docs")
installed=$(ls "$pcdir" | sed -n 's/\.pc$//p' | sort)
[ -n "$listed" ] && [ "$listed" = "$installed" ] ||
  { echo "docs/deployment.md lists the .pc files:"; echo "${listed:-(none)}"; echo "the install tree has:"; echo "$installed"; fail=1; }
[ $fail -eq 0 ] && echo "ok: install tree $prefix"
exit $fail
