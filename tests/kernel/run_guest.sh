#!/usr/bin/env bash
# Boots the kernel test guest once for one scenario and reports its result.
#
#   run_guest.sh IMAGE_DIR SCENARIO TIMEOUT_S [SMP]
#
# IMAGE_DIR holds vmlinuz and initramfs.cpio (make_initramfs.sh). qemu runs in
# software emulation (TCG, no KVM needed), without network, with the guest
# console on this process's stdout; -no-reboot plus the guest's poweroff end
# it, and `timeout` bounds it. Exit 0 when the guest printed rc=0, 77 (skip)
# with the reason when qemu or the image is missing, 1 otherwise, with the
# whole console output printed.
set -uo pipefail
images=$1 scenario=$2 limit_s=$3 smp=${4:-1}
if ! command -v qemu-system-x86_64 >/dev/null; then
  echo "SKIP: qemu-system-x86_64 is not installed (apt-get install qemu-system-x86; scripts/install-deps does)"
  exit 77
fi
if [ ! -f "$images/initramfs.cpio" ]; then
  echo "SKIP: no guest image: $(cat "$images/skip-reason" 2>/dev/null || echo "$images/initramfs.cpio missing (the kernel_guest_image test builds it)")"
  exit 77
fi
log=$(mktemp "${TMPDIR:-/tmp}/stiffrt_guest_${scenario}.XXXXXX")
trap 'rm -f "$log"' EXIT
start=$(date +%s.%N)
timeout --kill-after=10 "$limit_s" qemu-system-x86_64 \
  -accel tcg -cpu max -m 1024 -smp "$smp" \
  -kernel "$images/vmlinuz" -initrd "$images/initramfs.cpio" \
  -append "console=ttyS0 quiet loglevel=4 panic=-1 stiffrt.scenario=$scenario" \
  -nographic -monitor none -serial stdio -nic none -no-reboot < /dev/null > "$log" 2>&1
qemu_rc=$?
end=$(date +%s.%N)
result=$(grep -a 'STIFFRT-GUEST-RESULT' "$log" | tail -1)
rc=$(echo "$result" | sed -n 's/.* rc=\([0-9]*\).*/\1/p')
boot=$(grep -a 'stiffrt-guest: kernel' "$log" | sed -n 's/.*booted in \([0-9.]*\) s.*/\1/p')
wall=$(awk -v a="$start" -v b="$end" 'BEGIN{printf "%.1f", b - a}')
echo "run_guest: scenario $scenario: guest rc=${rc:-none}, qemu exit $qemu_rc, boot ${boot:-?} s (guest clock), wall $wall s"
if [ "$rc" = "0" ]; then
  # On success the scenario's own lines (not the kernel's) are enough.
  grep -a -v -E '^\[ *[0-9]+\.[0-9]+\]' "$log" | tr -d '\r'
  exit 0
fi
[ "$qemu_rc" = 124 ] && echo "run_guest: qemu killed after ${limit_s} s"
echo "---- guest console ----"
tr -d '\r' < "$log"
echo "---- end of guest console ----"
exit 1
