#!/bin/sh
# lintian finds no error in the .deb. The warnings we accept are listed in
# docs/deployment.md ("The Debian package") with the reason for each.
# Exit 77 (skipped) without lintian.
set -eu
deb=$1
command -v lintian >/dev/null 2>&1 || { echo "lintian not installed (scripts/install-deps)"; exit 77; }
out=$(lintian --no-tag-display-limit "$deb" 2>&1 || true)
echo "$out"
if echo "$out" | grep -q '^E: '; then
  echo "lintian reports errors"; exit 1
fi
echo "ok: lintian, no errors"
