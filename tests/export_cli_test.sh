#!/usr/bin/env bash
# End-to-end checks of evr-prepare --export-dimacs and --export-geojson: exit codes, the files
# and their counts, clear errors. With the shared data present, the Germany and Heidelberg data
# sets are prepared and exported too. Usage: export_cli_test.sh PATH/TO/evr-prepare
set -uo pipefail
prepare=$1
data=${EVR_DATA_DIR:-${EVR_SOURCE_DIR:-$(dirname "$0")/..}/../shared/data}
source "$(dirname "$0")/cli_check.sh"

# The counts in each DIMACS problem line match the data lines; the arc lines of -t.gr, -e.gr
# and -te.txt agree in number; the GeoJSON has one feature per arc and station (jq, if present).
check_files() {  # check_files NAME PREFIX GEOJSON ARCS ALTERNATIVES STATIONS
  local name=$1 prefix=$2 geojson=$3 arcs=$4 alternatives=$5 stations=$6 f
  for f in "$prefix.co" "$prefix-t.gr" "$prefix-e.gr" "$prefix-te.txt" "$prefix-stations.txt"; do
    [[ -s $f ]] || { fail "$name: $f missing"; return; }
    ls "$f.tmp" >/dev/null 2>&1 && { fail "$name: $f.tmp left behind"; return; }
  done
  awk '/^p aux sp co /{n=$5} /^v /{v++} END{exit !(n>0 && n==v)}' "$prefix.co" || { fail "$name: .co counts"; return; }
  for f in "$prefix-t.gr" "$prefix-e.gr"; do
    awk -v m="$alternatives" '/^p sp /{p=$4} /^a /{a++; if ($4 < 1) bad=1} END{exit !(p==m && a==m && !bad)}' "$f" \
      || { fail "$name: $f counts"; return; }
  done
  awk -v m="$alternatives" '/^p te /{p=$4} /^[0-9]/{a++} END{exit !(p==m && a==m)}' "$prefix-te.txt" \
    || { fail "$name: -te.txt counts"; return; }
  awk -v k="$stations" '/^p stations /{p=$3} /^[0-9]/{s++} END{exit !(p==k && s==k)}' "$prefix-stations.txt" \
    || { fail "$name: stations counts"; return; }
  grep -q "^c source: .*fingerprint [0-9a-f]\{16\}" "$prefix-t.gr" || { fail "$name: no fingerprint comment"; return; }
  if command -v jq >/dev/null; then
    local counts
    counts=$(jq -r '[([.features[] | select(.geometry.type == "LineString")] | length),
                     ([.features[] | select(.geometry.type == "Point")] | length)] | join(" ")' "$geojson") \
      || { fail "$name: GeoJSON does not parse"; return; }
    [[ $counts == "$arcs $stations" ]] || { fail "$name: GeoJSON has $counts features, expected $arcs $stations"; return; }
  fi
  passes=$((passes + 1))
}

summary_value() { grep -E "^$2: " <<<"$1" | head -1 | sed 's/^[^:]*: //'; }

prepare_and_export() {  # NAME EVR -- prepare args...
  local name=$1 evr=$2 out
  shift 3
  out=$("$prepare" "$@" --out "$evr" --no-progress 2>/dev/null) || { fail "$name: prepare failed"; return; }
  check "$name dimacs" 0 "^dimacs export: " -- "$prepare" --export-dimacs "$work/$name" "$evr" --no-progress
  check "$name geojson" 0 "^geojson export: " -- "$prepare" --export-geojson "$work/$name.geojson" "$evr"
  check_files "$name files" "$work/$name" "$work/$name.geojson" "$(summary_value "$out" arcs)" \
    "$(summary_value "$out" 'arc alternatives')" "$(summary_value "$out" stations)"
}

triangle_graphml "$work/triangle.graphml" motorway primary secondary
printf 'id,name,lat,lon,points,kw\nnear,"Near ""quoted"" name",49.001,8.05,4,150\n' >"$work/stations.csv"
prepare_and_export triangle "$work/t.evr" -- --roads "$work/triangle.graphml" --stations "$work/stations.csv" \
  --profile autobahn

check "both exports at once" 0 "^geojson export: " -- "$prepare" --export-dimacs "$work/both" "$work/t.evr" \
  --export-geojson "$work/both.geojson" "$work/t.evr" --no-progress
check "export needs two values" 2 "export-dimacs needs 2 values" -- "$prepare" --export-dimacs "$work/x"
check "export with --roads" 2 "cannot be combined" -- "$prepare" --export-geojson "$work/x.geojson" "$work/t.evr" \
  --roads "$work/triangle.graphml"
check "export of a missing data set" 1 "nope.evr" -- "$prepare" --export-dimacs "$work/x" "$work/nope.evr"
check "export into a missing directory" 1 "cannot create" -- "$prepare" --export-geojson "$work/no/dir.geojson" "$work/t.evr"
cp "$work/t.evr" "$work/broken.evr"
printf '\xff' | dd of="$work/broken.evr" bs=1 seek=$(( $(stat -c %s "$work/t.evr") / 2 )) conv=notrunc status=none
check "export of a corrupt data set" 1 "(is|table) corrupt" -- "$prepare" --export-dimacs "$work/x" "$work/broken.evr"

csv="$data/charging/bnetza-ladesaeulenregister-2022-01-01.csv"
if [[ -f "$data/roads/de-etisplus-impact-graph.graphml" && -f $csv ]]; then
  prepare_and_export germany "$work/germany.evr" -- --roads "$data/roads/de-etisplus-impact-graph.graphml" \
    --stations "$csv" --profile autobahn
else
  echo "skipped: Germany data not found under $data"
fi
if [[ -f "$data/osm/heidelberg-ors.osm.pbf" && -f $csv ]]; then
  prepare_and_export heidelberg "$work/heidelberg.evr" -- --roads "$data/osm/heidelberg-ors.osm.pbf" --stations "$csv"
else
  echo "skipped: Heidelberg data not found under $data"
fi

finish
