#!/bin/sh
# Each installed .pc file gives flags that compile and link a program using
# that library (pkg-config only, no CMake), and the program runs.
set -eu
prefix=$1 work=$2 cxx=$3 srcdir=$4
rm -rf "$work"; mkdir -p "$work"
PKG_CONFIG_PATH=$(ls -d "$prefix"/lib/pkgconfig "$prefix"/lib/*/pkgconfig 2>/dev/null | tr '\n' ':')
export PKG_CONFIG_PATH
for lib in core drivers sim-bus firmware-rt sim-link; do
  pc=stiffrt-$lib
  flags=$(pkg-config --cflags --libs "$pc") || { echo "pkg-config $pc failed"; exit 1; }
  [ "$(pkg-config --modversion "$pc")" = "$(cat "$srcdir/../../CMakeLists.txt" | sed -n 's/^project(stiffrt VERSION \([0-9.]*\).*/\1/p')" ] ||
    { echo "$pc: version differs from project()"; exit 1; }
  # shellcheck disable=SC2086
  "$cxx" -o "$work/use_$lib" "$srcdir/pkg_config_use_$lib.cpp" $flags || { echo "$pc: $flags"; exit 1; }
  "$work/use_$lib" "$prefix/share/stiffrt/config/demo_4link_sim.yaml" || { echo "use_$lib failed"; exit 1; }
done
echo "ok: pkg-config for the five libraries"
