#!/usr/bin/env bash
# Issue #20 item 1: a data set whose checksums are valid but whose indices are not is refused by
# evr-prepare --verify and by both servers at start, naming the section, instead of crashing a
# later query. One index of each routing section is broken by evr-corrupt-dataset.
# Usage: dataset_corrupt_cli_test.sh EVR_PREPARE EVR_CORRUPT_DATASET ROUTER_SERVER CSDB_SERVER
set -uo pipefail
prepare=$1 corrupt=$2 router=$3 csdb=$4
source "$(dirname "$0")/cli_check.sh"

triangle_graphml "$work/triangle.graphml" primary primary secondary
printf 'id,name,lat,lon,points,kw\na,A,49.0,8.0,4,150\nb,B,49.0,8.1,2,50\nc,C,49.05,8.05,2,50\n' >"$work/stations.csv"
check "prepare" 0 "stations attached: 3" -- "$prepare" --roads "$work/triangle.graphml" \
  --stations "$work/stations.csv" --out "$work/t.evr" --no-progress
check "the good data set loads" 0 "^nodes: [0-9]+$" -- "$prepare" --verify "$work/t.evr"

# broken SECTION INDEX HEXVALUE PATTERN: the three programs refuse the copy with PATTERN.
broken() {
  local section=$1 index=$2 value=$3 pattern=$4 out=$work/$1.$2.evr
  check "corrupt $section[$index]" 0 "" -- "$corrupt" "$work/t.evr" "$out" "$section" "$index" "$value"
  check "verify refuses $section[$index]" 1 "$pattern" -- "$prepare" --verify "$out"
  check "router-server refuses $section[$index]" 1 "$pattern" -- timeout 60 "$router" --dataset "$out" \
    --listen 127.0.0.1:0 --log-level warn
}
# The issue's two cases, then one index of every other routing section.
broken trees.0.first_label 1 BF800000 "station trees 'trees.0' are inconsistent"
broken pch.0.unpack_first 0 FFFFFFFF "Pareto CH 'pch.0' is inconsistent"
broken trees.0.parent 1 7FFFFFFF "station trees 'trees.0' are inconsistent"
broken trees.0.first_cost 1 7FFFFFFF "station trees 'trees.0' are inconsistent"
broken trees.0.node_rank 0 7FFFFFFF "station trees 'trees.0' are inconsistent"
broken ch.time.first_up 1 7FFFFFFF "contraction hierarchy 'ch.time' is inconsistent"
broken ch.energy.up_head 0 7FFFFFFF "contraction hierarchy 'ch.energy' is inconsistent"
broken pch.0.first_up 1 7FFFFFFF "Pareto CH 'pch.0' is inconsistent"
broken table.pair_target 0 7FFFFFFF "station table 'table.\*' is inconsistent"
broken table.first_byte 1 7FFFFFFFFF "station table 'table.\*' is inconsistent"
broken pairs.pair_target 0 7FFFFFFF "station pairs 'pairs.\*' are inconsistent"
broken pairs.first_pair 1 7FFFFFFF "station pairs 'pairs.\*' are inconsistent"
broken network.head 0 7FFFFFFF "data set network is inconsistent"

# csdb-server reads the stations only: a station's node beyond the network is refused at start.
"$corrupt" "$work/t.evr" "$work/station.evr" station.node 0 7FFFFFFF
check "csdb-server refuses a station beyond the network" 1 "data set network is inconsistent" -- \
  timeout 60 "$csdb" --dataset "$work/station.evr" --listen 127.0.0.1:0 --store none --log-level warn

finish
