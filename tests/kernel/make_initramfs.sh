#!/usr/bin/env bash
# Builds the initramfs the kernel guest tests boot: busybox, the project's
# binaries and test binaries with the shared libraries ldd names, can-utils,
# iproute2 (ip, tc), the kernel's modules (can, can-raw, can-gw, can-dev, vcan, sch_tbf and
# whatever modules.dep says they need) and the guest scripts. Binaries, test
# data and configs keep their absolute host paths, so the paths compiled into
# the test binaries hold in the guest too.
#
#   make_initramfs.sh SOURCE_DIR OUT_DIR KERNEL_ROOT BINARY...
#
# Writes OUT_DIR/initramfs.cpio (uncompressed: the emulated guest unpacks it
# faster than it would inflate it) and OUT_DIR/vmlinuz. Exit 77 with the reason
# when something it needs is missing.
set -euo pipefail
src=$1 out=$2 kroot=$3
shift 3
skip() { echo "make_initramfs: SKIP: $*" >&2; echo "$*" > "$out/skip-reason"; exit 77; }
mkdir -p "$out"
rm -f "$out/skip-reason" "$out/initramfs.cpio"
command -v busybox >/dev/null || skip "busybox is not installed (apt-get install busybox-static)"
busybox_bin=$(command -v busybox)
{ ldd "$busybox_bin" 2>&1 || true; } | grep -q 'not a dynamic' || skip "$busybox_bin is not static (apt-get install busybox-static)"
version=$(ls "$kroot/lib/modules" 2>/dev/null | head -1)
[ -n "$version" ] && [ -f "$kroot/boot/vmlinuz-$version" ] || skip "no kernel under $kroot (scripts/fetch-guest-kernel)"
moddir="$kroot/lib/modules/$version"
[ -f "$moddir/modules.dep" ] || skip "$moddir/modules.dep missing (scripts/fetch-guest-kernel makes it)"

root=$(mktemp -d "$out/root.XXXXXX")
trap 'rm -rf "$root"' EXIT
mkdir -p "$root"/{bin,sbin,usr/bin,usr/sbin,proc,sys,dev,tmp,run,etc,lib/modules,scenarios,var/log}
cp "$busybox_bin" "$root/bin/busybox"

# A binary and every shared library it loads, at the same paths.
add_binary() {
  local b=$1
  [ -x "$b" ] || skip "$b is missing (build it first)"
  mkdir -p "$root$(dirname "$b")"
  cp -L "$b" "$root$b"
  ldd "$b" 2>/dev/null | awk '$2 == "=>" && $3 ~ /^\// {print $3} $1 ~ /^\// {print $1}' | while read -r lib; do
    [ -f "$root$lib" ] && continue
    mkdir -p "$root$(dirname "$lib")"
    cp -L "$lib" "$root$lib"
  done
}
: > "$root/etc/stiffrt-env"
for b in "$@"; do
  b=$(realpath "$b")  # the guest finds it at the same absolute path
  add_binary "$b"
  # STIFFRT_BIN_<name> for the guest scripts (stiffrt-sim -> STIFFRT_BIN_stiffrt_sim).
  echo "export STIFFRT_BIN_$(basename "$b" | tr -c 'A-Za-z0-9\n' _)=$b" >> "$root/etc/stiffrt-env"
done
for tool in candump canplayer cansend cangen ip tc; do
  p=$(command -v "$tool") || skip "$tool is not installed (apt-get install can-utils iproute2)"
  add_binary "$p"
done
# busybox sh runs its own applets before PATH: route `ip` to iproute2's.
echo "ip() { $(command -v ip) \"\$@\"; }" >> "$root/etc/stiffrt-env"
echo "tc() { $(command -v tc) \"\$@\"; }" >> "$root/etc/stiffrt-env"
# The loader by its canonical name too (ldd prints /lib64/ld-linux-x86-64.so.2).
for ld in /lib64/ld-linux-x86-64.so.2; do
  [ -e "$root$ld" ] || { mkdir -p "$root/lib64"; cp -L "$ld" "$root$ld"; }
done

# Kernel modules: the wanted ones after their dependencies, per modules.dep.
order=()
want_module() {
  local rel=$1 line dep
  for done_rel in "${order[@]:-}"; do [ "$done_rel" = "$rel" ] && return 0; done
  line=$(grep -E "^${rel}:" "$moddir/modules.dep") || skip "modules.dep has no $rel"
  for dep in ${line#*:}; do want_module "$dep"; done
  order+=("$rel")
}
# sch_tbf: a queue discipline that holds frames, so that a vcan can give ENOBUFS.
for name in can can-raw can-gw can-dev vcan sch_tbf; do
  rel=$(grep -oE "^[^:]*/${name}\.ko(\.xz|\.zst|\.gz)?:" "$moddir/modules.dep" | head -1 | tr -d :)
  [ -n "$rel" ] || skip "the kernel has no module $name"
  want_module "$rel"
done
mkdir -p "$root/lib/modules/$version"
: > "$root/etc/stiffrt-modules"
for rel in "${order[@]}"; do
  mkdir -p "$root/lib/modules/$version/$(dirname "$rel")"
  cp "$moddir/$rel" "$root/lib/modules/$version/$rel"
  echo "/lib/modules/$version/$rel" >> "$root/etc/stiffrt-modules"
done

# Test data and configs at their source paths; the guest scripts.
for d in tests config; do
  mkdir -p "$root$src"
  cp -r "$src/$d" "$root$src/$d"
done
cp "$src/tests/kernel/guest/init" "$root/init"
cp "$src"/tests/kernel/guest/scenarios/*.sh "$root/scenarios/"
chmod +x "$root/init"
echo "$src" > "$root/etc/stiffrt-source-dir"

(cd "$root" && find . | LC_ALL=C sort | busybox cpio -o -H newc > "$out/initramfs.cpio.tmp" 2>/dev/null)
mv "$out/initramfs.cpio.tmp" "$out/initramfs.cpio"
cp "$kroot/boot/vmlinuz-$version" "$out/vmlinuz"
echo "make_initramfs: $out/initramfs.cpio ($(du -h "$out/initramfs.cpio" | cut -f1)), kernel $version, modules:" \
     "$(xargs -n1 basename < "$root/etc/stiffrt-modules" | tr '\n' ' ')"
