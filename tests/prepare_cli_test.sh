#!/usr/bin/env bash
# End-to-end checks of the evr-prepare command line: exit codes, summary lines, --verify, and
# clear errors for bad input. Usage: prepare_cli_test.sh PATH/TO/evr-prepare
set -uo pipefail
prepare=$1
source "$(dirname "$0")/cli_check.sh"

# A tiny two-way road triangle as GraphML, and two stations of our own CSV format.
triangle_graphml "$work/triangle.graphml" primary primary secondary
printf 'id,name,lat,lon,points,kw\nnear,Near,49.001,8.05,4,150\nfar,Far,50.0,9.0,2,50\nbad,Bad,91,8.0,2,50\n' >"$work/stations.csv"

check "usage" 2 "usage:" -- "$prepare"
check "unknown flag" 2 "unknown argument" -- "$prepare" --frobnicate
check "prepare" 0 "stations attached: 1" -- "$prepare" --roads "$work/triangle.graphml" \
  --stations "$work/stations.csv" --out "$work/t.evr" --no-progress
check "left out" 0 "stations left out: 1" -- "$prepare" --verify "$work/t.evr"
check "verify nodes" 0 "^nodes: 4$" -- "$prepare" --verify "$work/t.evr"
check "bad station row reported" 0 "line 4" -- "$prepare" --roads "$work/triangle.graphml" \
  --stations "$work/stations.csv" --out "$work/t2.evr" --no-progress
# Issue #20 item 3: 2^31 - 1 points at one station went into the data set (exit 0).
printf 'id,name,lat,lon,points,kw\nnear,Near,49.001,8.05,2147483647,150\nhot,Hot,49.002,8.05,2,5000\nok,Ok,49.003,8.05,1000,4000\n' \
  >"$work/huge.csv"
check "station points beyond the limit reported" 0 "line 2: points '2147483647' is not an integer in 1..1000" -- \
  "$prepare" --roads "$work/triangle.graphml" --stations "$work/huge.csv" --out "$work/huge.evr" --no-progress
check "station power beyond the limit reported" 0 "line 3: kw '5000' is not in \(0, 4000\]" -- \
  "$prepare" --roads "$work/triangle.graphml" --stations "$work/huge.csv" --out "$work/huge.evr" --no-progress
check "only the station within the limits is kept" 0 "stations read: 1$" -- "$prepare" --verify "$work/huge.evr"
# Issue #16 item 2: the register's chargers of an earlier day.
{
  printf 'Betreiber;Breitengrad;Längengrad;Inbetriebnahmedatum;Art der Ladeeinrichung;Anzahl Ladepunkte;P1 [kW]\n'
  printf 'Old;49.001;8.05;2019-06-01;Schnellladeeinrichtung;2;50\nNew;49.002;8.05;2021-06-01;Schnellladeeinrichtung;4;150\n'
} >"$work/bnetza.csv"
check "both register chargers" 0 "stations attached: 2" -- "$prepare" --roads "$work/triangle.graphml" \
  --stations "$work/bnetza.csv" --out "$work/b.evr" --no-progress
check "commissioned before 2020" 0 "stations attached: 1" -- "$prepare" --roads "$work/triangle.graphml" \
  --stations "$work/bnetza.csv" --commissioned-before 2020-01-01 --out "$work/b.evr" --no-progress
check "bad commissioning date" 2 "not a date" -- "$prepare" --roads "$work/triangle.graphml" \
  --stations "$work/bnetza.csv" --commissioned-before 2020-02-30 --out "$work/b.evr"
check "date filter without dates" 1 "needs a BNetzA register" -- "$prepare" --roads "$work/triangle.graphml" \
  --stations "$work/stations.csv" --commissioned-before 2020-01-01 --out "$work/b.evr"
check "missing roads file" 1 "nope.osm.pbf" -- "$prepare" --roads "$work/nope.osm.pbf" --out "$work/x.evr"
check "unknown road format" 1 "unknown road file format" -- "$prepare" --roads "$work/stations.csv" --out "$work/x.evr"
printf 'class living_street\n' >"$work/only-living.profile"
check "no matching roads" 1 "no edges left|no road segments" -- "$prepare" --roads "$work/triangle.graphml" \
  --profile "$work/only-living.profile" --out "$work/x.evr"
check "unknown profile" 1 "neither a built-in profile" -- "$prepare" --roads "$work/triangle.graphml" \
  --profile nosuch --out "$work/x.evr"
sed 's/<data key="x">8.1<\/data>//' "$work/triangle.graphml" >"$work/nocoord.graphml"
check "graphml without coordinates" 1 "has no x" -- "$prepare" --roads "$work/nocoord.graphml" --out "$work/x.evr"
check "bad snap distance" 2 "max-snap-km" -- "$prepare" --roads "$work/triangle.graphml" --max-snap-km nan --out "$work/x.evr"

# A flipped byte anywhere past the header is found and named, in a section or in padding.
size=$(stat -c %s "$work/t.evr")
for offset in $((size / 2)) $((size - 70)) $((size - 1)); do
  cp "$work/t.evr" "$work/broken.evr"
  printf '\xff' | dd of="$work/broken.evr" bs=1 seek=$offset conv=notrunc status=none
  check "corrupt data set at $offset" 1 "((section '.*'|padding after .*) is|section table) corrupt" -- "$prepare" --verify "$work/broken.evr"
done
head -c 100 "$work/t.evr" >"$work/short.evr"
check "truncated data set" 1 "truncated" -- "$prepare" --verify "$work/short.evr"

finish
