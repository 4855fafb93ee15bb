#!/bin/sh
# The shipped unit parses for systemd (systemd-analyze verify, with ExecStart
# pointed at an existing program and without its man page reference, since
# stiffrt is not installed here; tests/package checks both in the .deb), restarts
# nothing, and grants exactly the two capabilities docs/deployment.md names.
# Exit 77 (ctest: skipped) without systemd-analyze.
set -eu
unit="$1"
command -v systemd-analyze >/dev/null 2>&1 || { echo "systemd-analyze not installed"; exit 77; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
sed -e 's#/usr/bin/stiffrt#/bin/true#' -e 's#man:stiffrt(1) ##' "$unit" > "$tmp/stiffrt.service"
systemd-analyze verify "$tmp/stiffrt.service"
grep -qx 'Restart=no' "$unit" || { echo "$unit: expected Restart=no"; exit 1; }
grep -qx 'AmbientCapabilities=CAP_SYS_NICE CAP_IPC_LOCK' "$unit" || { echo "$unit: expected the two ambient capabilities"; exit 1; }
if grep -q '^WantedBy=' "$unit"; then echo "$unit: must not start at boot by itself"; exit 1; fi
echo "ok: $unit"
