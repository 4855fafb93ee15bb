#!/bin/sh
# cpack makes stiffrt_<version>-<revision>_amd64.deb from this build tree; its control
# data says what the issue asks, and cpack does not warn: Depends from the shared libraries
# (dpkg-shlibdeps), the site config as a conffile, a postinst.
set -eu
build=$1 out=$2 deb=$3
rm -rf "$out"
(cd "$build" && cpack -G DEB -B "$out" --config "$build/CPackConfig.cmake") > "$out.log" 2>&1 ||
  { cat "$out.log"; exit 1; }
[ -f "$deb" ] || { echo "no $deb:"; ls "$out"; cat "$out.log"; exit 1; }
fail=0
# cpack warns of nothing (a shlibs scan once warned that the Python module,
# like every CPython extension, has no soname).
if grep -i -B1 -A2 'warning' "$out.log"; then echo "cpack warned (above)"; fail=1; fi
depends=$(dpkg-deb -f "$deb" Depends)
echo "Depends: $depends"
for lib in libc6 libstdc++6 libyaml-cpp0.7 liblcm1; do
  echo "$depends" | grep -q "$lib" || { echo "Depends lacks $lib (shlibdeps)"; fail=1; }
done
[ "$(dpkg-deb -f "$deb" Version)" = "$(basename "$deb" | sed 's/^stiffrt_\([^_]*\)_.*/\1/')" ] ||
  { echo "Version field differs from the file name"; fail=1; }
[ "$(dpkg-deb -f "$deb" Package)" = stiffrt ] || { echo "Package is not stiffrt"; fail=1; }
[ "$(dpkg-deb -f "$deb" Architecture)" = amd64 ] || { echo "Architecture is not amd64"; fail=1; }
ctrl=$(mktemp -d); trap 'rm -rf "$ctrl"' EXIT
dpkg-deb -e "$deb" "$ctrl"
grep -qx /etc/stiffrt/robot.yaml "$ctrl/conffiles" || { echo "/etc/stiffrt/robot.yaml is not a conffile"; fail=1; }
[ -x "$ctrl/postinst" ] || { echo "no postinst"; fail=1; }
[ $fail -eq 0 ] && echo "ok: $deb"
exit $fail
