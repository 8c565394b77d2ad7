#!/usr/bin/env bash
# Fails when a source file includes a header of a stage that comes later in the pipeline
# (an include that runs back up): lang -> world -> motion -> {dfa} -> game -> emit -> sim ->
# driver -> tool, with the runtime standing alone (standard library only). Each area lists
# the areas it may include besides itself; the per-stage include paths of CMakeLists.txt
# (rsc_stage_library) enforce the same at build time. Prints every offending include with
# its file and line. Run from scripts/test.sh; takes well under a second.
set -euo pipefail
cd "$(dirname "$0")/.."

# area -> areas it may include (besides itself).
declare -A allowed=(
  [lang]=""
  [compiler/world]="lang"
  [compiler/motion]="lang compiler/world"
  [compiler/dfa]="lang"
  [compiler/game]="lang compiler/world compiler/motion compiler/dfa"
  [compiler/emit]="lang compiler/world compiler/motion compiler/dfa compiler/game runtime"
  [compiler/sim]="lang compiler/world compiler/motion compiler/dfa compiler/game compiler/emit runtime"
  [compiler/driver]="lang compiler/world compiler/motion compiler/dfa compiler/game compiler/emit compiler/sim runtime"
  [runtime]=""
  [tool]="lang compiler/world compiler/motion compiler/dfa compiler/game compiler/emit compiler/sim compiler/driver runtime"
)

# The area of a file or of an include path.
area_of() {
  case "$1" in
    lang/*) echo lang ;;
    compiler/*/*) echo "$1" | cut -d/ -f1-2 ;;
    runtime/*|rsc/*|rsc_runtime.h) echo runtime ;;
    tool/*) echo tool ;;
    *) echo "" ;;
  esac
}

bad=0
checked=0
while IFS= read -r file; do
  from=$(area_of "$file")
  [ -n "$from" ] || continue
  if [ -z "${allowed[$from]+x}" ]; then
    echo "$file: error: area \`$from\` is not in scripts/check_includes.sh; add it with the areas it may use" >&2
    bad=1
    continue
  fi
  while IFS=: read -r line inc; do
    inc=${inc#*\"}; inc=${inc%\"*}
    to=$(area_of "$inc")
    checked=$((checked + 1))
    # Includes relative to the file's own directory ("x.hpp") and unknown roots stay local.
    [ -n "$to" ] || continue
    [ "$to" = "$from" ] && continue
    ok=0
    for a in ${allowed[$from]}; do [ "$a" = "$to" ] && ok=1; done
    if [ $ok -eq 0 ]; then
      echo "$file:$line: error: \`$from\` includes \"$inc\" of \`$to\`, which it may not use (may use: ${allowed[$from]:-nothing else})" >&2
      bad=1
    fi
  done < <(grep -n '^[[:space:]]*#[[:space:]]*include[[:space:]]*"' "$file" || true)
done < <(find lang compiler runtime tool \( -name '*.cpp' -o -name '*.hpp' -o -name '*.h' \) | sort)

if [ $bad -ne 0 ]; then
  echo "check_includes: includes run back up the pipeline (see above)" >&2
  exit 1
fi
echo "check_includes: ok ($checked includes)"
