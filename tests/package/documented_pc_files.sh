#!/bin/sh
# The pkg-config files docs/deployment.md says the package ships, one name a
# line, sorted: the `pkgconfig/` (`a`, `b`, ...) list in its package table.
set -eu
sed -n 's/.*`pkgconfig\/` (\([^)]*\)).*/\1/p' "$1" | tr ',' '\n' | tr -d '` ' | sed '/^$/d' | sort
