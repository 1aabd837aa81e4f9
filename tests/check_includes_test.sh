#!/usr/bin/env bash
# scripts/check-includes on small trees: a clean one passes, each kind of violation fails and is named.
# Usage: check_includes_test.sh PATH/TO/check-includes
set -uo pipefail
checker=$1
source "$(dirname "$0")/cli_check.sh"

tree() {  # a fresh tree with three modules: base <- network <- search
  rm -rf "$work/t" && mkdir -p "$work/t/router/base" "$work/t/router/network" "$work/t/router/search" "$work/t/csdb" "$work/t/client"
  printf 'base:\nnetwork: base\nsearch: base network\n' >"$work/t/router/modules.txt"
  printf '#include <vector>\n' >"$work/t/router/base/geo.h"
  printf '#include "router/base/geo.h"\n' >"$work/t/router/network/road.h"
  printf '#include "router/network/road.h"\n#include "router/base/geo.h"\n' >"$work/t/router/search/ch.h"
  printf '#include "csdb/time.h"\n' >"$work/t/csdb/db.h"
}

tree
check "clean tree" 0 "no violation" -- "$checker" --root "$work/t"
tree; printf '#include "router/search/ch.h"\n' >>"$work/t/router/network/road.h"
check "upward include" 1 "module network may not include search" -- "$checker" --root "$work/t"
tree; printf 'base:\nnetwork: base\nsearch: base network\n' >"$work/t/router/modules.txt"
printf '#include "router/network/road.h"\n' >>"$work/t/router/base/geo.h"
check "cycle" 1 "cycle: base -> network -> base" -- "$checker" --root "$work/t"
tree; printf '#include <grpcpp/grpcpp.h>\n' >>"$work/t/router/search/ch.h"
check "gRPC in the core" 1 "core includes grpcpp" -- "$checker" --root "$work/t"
tree; printf '#include "router/base/geo.h"\n' >>"$work/t/csdb/db.h"
check "csdb includes router" 1 "never include each other" -- "$checker" --root "$work/t"
tree; printf '#include "server/router_service.h"\n' >"$work/t/client/main.cc"
check "client includes server" 1 "client/ includes server/" -- "$checker" --root "$work/t"
tree; mkdir -p "$work/t/router/extra"; printf '\n' >"$work/t/router/extra/x.h"
check "unlisted module" 1 "module extra is not in router/modules.txt" -- "$checker" --root "$work/t"
tree; printf 'base:\nnetwork: base search\nsearch: base network\n' >"$work/t/router/modules.txt"
check "rules that are not lowest-first" 1 "not listed before it" -- "$checker" --root "$work/t"

finish
