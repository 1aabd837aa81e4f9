#!/usr/bin/env bash
# docker/entrypoint.sh without Docker (issue #20 items 10, 11): programs that print their
# arguments stand in for the servers. The token never reaches a command line; a secret file
# becomes --token-file, and a token turns --protect-vehicle-reads on unless switched off.
# Usage: entrypoint_test.sh ENTRYPOINT
set -uo pipefail
entrypoint=$1
source "$(dirname "$0")/cli_check.sh"

mkdir -p "$work/bin"
for p in csdb-server evr-fleet router-server; do
  printf '#!/bin/sh\necho "%s $*"\n' "$p" >"$work/bin/$p"
  chmod +x "$work/bin/$p"
done
secret=tok-$RANDOM-secret
printf '%s\n' "$secret" >"$work/token"
run() { env -u EVR_TOKEN -u EVR_TOKEN_FILE PATH="$work/bin:$PATH" EVR_TOKEN_FILE="$work/none" "$@"; }

check "csdb: secret file" 0 "--token-file $work/token --protect-vehicle-reads" -- \
  run EVR_TOKEN_FILE="$work/token" sh "$entrypoint" csdb-server
check "csdb: \$EVR_TOKEN protects too" 0 "--protect-vehicle-reads" -- run EVR_TOKEN="$secret" sh "$entrypoint" csdb-server
out=$(run EVR_TOKEN_FILE="$work/token" EVR_PROTECT_VEHICLE_READS=0 sh "$entrypoint" csdb-server)
if grep -q protect <<<"$out"; then fail "EVR_PROTECT_VEHICLE_READS=0 ignored: $out"; else passes=$((passes + 1)); fi
out=$(run sh "$entrypoint" csdb-server)
if grep -q -- "--token\|protect" <<<"$out"; then fail "no token, yet: $out"; else passes=$((passes + 1)); fi
out=$(run EVR_TOKEN="$secret" sh "$entrypoint" csdb-server; run EVR_TOKEN="$secret" sh "$entrypoint" evr-fleet)
if grep -q -- "$secret" <<<"$out"; then fail "the token is on a command line: $out"; else passes=$((passes + 1)); fi
check "fleet: secret file" 0 "^evr-fleet --token-file $work/token" -- \
  run EVR_TOKEN_FILE="$work/token" sh "$entrypoint" evr-fleet --router lb:50051

echo "$passes passed, $failures failed"
[[ $failures -eq 0 ]]
