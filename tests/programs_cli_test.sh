#!/usr/bin/env bash
# The command-line conventions every program shares (router/tools/flags.h): --help prints the usage
# and exits 0, --version prints "NAME VERSION (data set format N)" and exits 0, and an unknown flag
# exits 2 naming the flag.
# Usage: programs_cli_test.sh VERSION NAME=PATH...
set -uo pipefail
version=$1
shift
source "$(dirname "$0")/cli_check.sh"

v=${version//./\\.}
for program in "$@"; do
  name=${program%%=*}
  path=${program#*=}
  check "$name --help" 0 "^usage:" -- "$path" --help
  check "$name -h" 0 "^usage:" -- "$path" -h
  check "$name --version" 0 "^$name $v \(data set format [0-9]+\)$" -- "$path" --version
  check "$name unknown flag" 2 "unknown argument '--no-such-flag'" -- "$path" --no-such-flag
  # --help goes to stdout, so that `PROGRAM --help | less` works.
  help=$("$path" --help 2>/dev/null)
  if grep -q "^usage:" <<<"$help"; then passes=$((passes + 1)); else fail "$name --help: not on stdout"; fi
done

# evr-bench's families parse flags of their own, with the same conventions.
for program in "$@"; do
  [[ ${program%%=*} == evr-bench ]] || continue
  bench=${program#*=}
  check "evr-bench dataset --help" 0 "^usage: evr-bench dataset" -- "$bench" dataset --help
  check "evr-bench dataset unknown flag" 2 "unknown argument '--no-such-flag'" -- "$bench" dataset --no-such-flag
  check "evr-bench routing bad number" 2 "--pairs: 'x' is not a whole number" -- "$bench" routing --pairs x
  check "evr-bench unknown family" 2 "unknown benchmark 'fly'" -- "$bench" fly
  check "evr-bench no family" 2 "NAME is required" -- "$bench"
done
finish
