#!/usr/bin/env bash
# ctest fixture of the kernel guest tests: fetch the Debian kernel into its
# cache when missing (scripts/fetch-guest-kernel, never installed on the host),
# then build the guest's initramfs from the freshly built binaries.
#   build_image.sh SOURCE_DIR IMAGE_DIR BINARY...
# Exit 77 (skip) with the reason when the kernel or a tool cannot be had.
set -uo pipefail
src=$1 images=$2
shift 2
mkdir -p "$images"
start=$(date +%s)
if ! kroot=$("$src/scripts/fetch-guest-kernel" ${STIFFRT_GUEST_KERNEL_CACHE:+"$STIFFRT_GUEST_KERNEL_CACHE"}); then
  echo "no Debian kernel: scripts/fetch-guest-kernel failed (see above)" > "$images/skip-reason"
  rm -f "$images/initramfs.cpio"
  echo "SKIP: $(cat "$images/skip-reason")"
  exit 77
fi
"$src/tests/kernel/make_initramfs.sh" "$src" "$images" "$kroot" "$@"
rc=$?
echo "build_image: $(( $(date +%s) - start )) s"
exit $rc
