#!/usr/bin/env bash
# The include graph of simulate/ from the compiler's dependency output (-MM, every header a file
# reaches, transitively): a component is a file's name without extension (x.hpp with x.cpp), and
#  - no component reaches one that reaches it back (no cycle: the interface does not know the
#    engines, an engine does not know the run driver's file, …);
#  - no engine (dsmc, edmd, and what only they use) reaches the run driver (run).
# usage: include_graph.sh SOURCE_DIR CXX
set -u
root="${1:?source dir}"
cxx="${2:?compiler}"
declare -A reaches  # component -> " dep dep … "
for file in "$root"/simulate/src/*.cpp "$root"/simulate/src/*.hpp "$root"/simulate/include/granfd/simulate/*.hpp; do
  name=$(basename "${file%.*}")
  deps=$("$cxx" -std=c++20 -MM -x c++ -I"$root/simulate/include" -I"$root/formats/include" -I"$root/core/include" -I"$root/simulate/src" \
    "$file" 2>/dev/null) || { echo "include_graph: $cxx -MM failed on $file" >&2; exit 1; }
  for dep in $(echo "$deps" | tr -d '\\' | cut -d: -f2-); do
    case "$dep" in
      "$root"/simulate/*)
        d=$(basename "${dep%.*}")
        [[ "$d" != "$name" && "${reaches[$name]:-}" != *" $d "* ]] && reaches[$name]+=" $d " ;;
    esac
  done
done
status=0
for a in "${!reaches[@]}"; do
  for b in ${reaches[$a]}; do
    if [[ "${reaches[$b]:-}" == *" $a "* && "$a" < "$b" ]]; then
      echo "include cycle in simulate/: $a reaches $b and $b reaches $a" >&2
      status=1
    fi
  done
done
for engine in dsmc edmd cell_grid pair_timing disk event_tree; do
  if [[ "${reaches[$engine]:-}" == *" run "* ]]; then
    echo "engine $engine reaches the run driver (run.hpp)" >&2
    status=1
  fi
done
[ $status -eq 0 ] && echo "simulate/: ${#reaches[@]} components, no include cycle, no engine reaching run.hpp"
exit $status
