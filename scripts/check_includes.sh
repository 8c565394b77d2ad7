#!/usr/bin/env bash
# Fails when a source file includes a header of a stage that comes later in the pipeline
# (an include that runs back up): lang -> world -> motion -> {dfa} -> game -> emit -> sim ->
# driver -> tool, with the runtime standing alone (standard library only) and its optional
# planning library (runtime/planning) on top of the world and motion stages, whose static
# core the simulator links. Each area lists
# the areas it may include besides itself; the per-stage include paths of CMakeLists.txt
# (rsc_stage_library) enforce the same at build time. Prints every offending include with
# its file and line. Run from scripts/test.sh; one pass of grep and awk.
set -euo pipefail
cd "$(dirname "$0")/.."

# area: the areas it may include (besides itself).
rules='
lang:
compiler/world: lang
compiler/motion: lang compiler/world
compiler/dfa: lang
compiler/game: lang compiler/world compiler/motion compiler/dfa
compiler/emit: lang compiler/world compiler/motion compiler/dfa compiler/game runtime
compiler/sim: lang compiler/world compiler/motion compiler/dfa compiler/game compiler/emit runtime runtime/planning
compiler/driver: lang compiler/world compiler/motion compiler/dfa compiler/game compiler/emit compiler/sim runtime runtime/planning
runtime:
runtime/planning: lang compiler/world compiler/motion runtime
tool: lang compiler/world compiler/motion compiler/dfa compiler/game compiler/emit compiler/sim compiler/driver runtime runtime/planning
'

files=$(find lang compiler runtime tool \( -name '*.cpp' -o -name '*.hpp' -o -name '*.h' \) | sort)
# "file:line:#include "path"" for every quoted include, then one awk pass.
grep -H -n '^[[:space:]]*#[[:space:]]*include[[:space:]]*"' $files /dev/null | awk -v rules="$rules" '
  function area(p,   a) {
    if (p ~ /^lang\//) return "lang"
    if (p ~ /^compiler\/[^\/]+\//) { split(p, a, "/"); return a[1] "/" a[2] }
    if (p ~ /^runtime\/planning\// || p == "rsc/planning.hpp" || p == "rsc/planning_core.hpp") return "runtime/planning"
    if (p ~ /^runtime\// || p ~ /^rsc\// || p == "rsc_runtime.h") return "runtime"
    if (p ~ /^tool\//) return "tool"
    return ""
  }
  BEGIN {
    n = split(rules, lines, "\n")
    for (i = 1; i <= n; ++i) {
      if (lines[i] == "") continue
      k = index(lines[i], ":"); name = substr(lines[i], 1, k - 1); known[name] = 1
      m = split(substr(lines[i], k + 1), deps, " ")
      for (j = 1; j <= m; ++j) ok[name, deps[j]] = 1
      may[name] = substr(lines[i], k + 2)
    }
    bad = 0; count = 0
  }
  {
    file = $0; sub(/:.*/, "", file)
    rest = substr($0, length(file) + 2); line = rest; sub(/:.*/, "", line)
    inc = rest; sub(/^[^"]*"/, "", inc); sub(/".*$/, "", inc)
    from = area(file); to = area(inc); ++count
    if (from == "") next
    if (!(from in known)) { printf "%s: error: area `%s` is not in scripts/check_includes.sh; add it with the areas it may use\n", file, from > "/dev/stderr"; bad = 1; next }
    if (to == "" || to == from || ((from, to) in ok)) next
    printf "%s:%s: error: `%s` includes \"%s\" of `%s`, which it may not use (may use: %s)\n", file, line, from, inc, to, (may[from] == "" ? "nothing else" : may[from]) > "/dev/stderr"
    bad = 1
  }
  END {
    if (bad) { print "check_includes: includes run back up the pipeline (see above)" > "/dev/stderr"; exit 1 }
    printf "check_includes: ok (%d includes)\n", count
  }'
