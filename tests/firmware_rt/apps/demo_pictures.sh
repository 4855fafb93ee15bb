#!/usr/bin/env bash
# ctest DemoPictures.<demo>: scripts/demo's pictures for one ready demo
# config. A 3 s lockstep run of `stiffrt` prints the summary scripts/demo
# reads; scripts/demo-pictures then draws the SFE/SFR at the pose of
# activation and at the stop from the same runtime config. Passes when both
# SVGs are whole documents and each region text names the SFR.
#   demo_pictures.sh SOURCE_DIR STIFFRT STIFFRT_ANALYZE CONFIG
set -euo pipefail
src=$1 stiffrt=$2 analyze=$3 config=$4
out=$(mktemp -d "${TMPDIR:-/tmp}/stiffrt_demo_pictures.XXXXXX")
trap 'rm -rf "$out"' EXIT
"$stiffrt" --config "$config" --lockstep --seconds 3 > "$out/run.txt" 2> "$out/run.err" || {
  echo "the run failed:"; tail -5 "$out/run.err"; exit 1; }
"$src/scripts/demo-pictures" "$config" "$out/run.txt" "$out" "$analyze"
for which in initial final; do
  svg=$out/sfr_$which.svg
  [ -s "$svg" ] || { echo "no $svg"; exit 1; }
  grep -q '<svg' "$svg" && tail -c 200 "$svg" | grep -q '</svg>' || { echo "$svg is not a whole SVG document"; exit 1; }
  grep -q 'SFR' "$out/region_$which.txt" || { echo "region_$which.txt names no SFR"; cat "$out/region_$which.txt"; exit 1; }
done
echo "demo pictures of $(basename "$config"): ok"
