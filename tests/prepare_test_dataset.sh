#!/usr/bin/env bash
# A ctest fixture: prepares a real data set once per test run for the tests that need a running
# router-server or a fleet day (evr_fleet_cli, evr_experiments_cli). Writes nothing and succeeds
# when the shared inputs are absent, so that those tests skip instead of failing.
# usage: prepare_test_dataset.sh EVR_PREPARE heidelberg|germany OUT.evr
set -euo pipefail
prepare=$1 name=$2 out=$3
data=${EVR_DATA_DIR:-${EVR_SOURCE_DIR:-$(dirname "$0")/..}/../shared/data}
stations=$data/charging/bnetza-ladesaeulenregister-2022-01-01.csv
case $name in
  heidelberg) roads=$data/osm/heidelberg-ors.osm.pbf profile=paper ;;
  germany) roads=$data/roads/de-etisplus-impact-graph.graphml profile=autobahn ;;
  *) echo "unknown data set '$name'" >&2; exit 2 ;;
esac
rm -f "$out"
if [[ ! -f $roads || ! -f $stations ]]; then
  echo "skipped: $roads or $stations not found"
  exit 0
fi
mkdir -p "$(dirname "$out")"
"$prepare" --roads "$roads" --stations "$stations" --profile "$profile" --max-snap-km 2 \
  --no-progress --log-level warn --out "$out"
