#!/usr/bin/env bash
# Runs scene.toml at several time steps and prints T_A, T_B (time averages, blocking errors).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
granfd="${GRANFD:-$here/../../build/bin/granfd}"
out="${OUT:-$(cd "$here/../.." && pwd)/out/dt-convergence}"  # git-ignored; printed at the end
mkdir -p "$out"
printf "%-8s %-8s %-22s %-22s\n" dt "nu*dt" T_A T_B
for dt in 0.4 0.2 0.1 0.05 0.025; do  # all divide the output interval 0.8
  "$granfd" simulate "$here/scene.toml" --set time.dt="$dt" -o "$out/run_$dt.h5" -q --overwrite > "$out/log_$dt.txt"
  ta=$(awk '$1 == "A" && NF >= 5 {print $4, $5, $6}' "$out/log_$dt.txt")
  tb=$(awk '$1 == "B" && NF >= 5 {print $4, $5, $6}' "$out/log_$dt.txt")
  # collision probability per particle per step: 2 · collisions / (N · production steps)
  coll=$(awk '/collisions:/ {print $2}' "$out/log_$dt.txt")
  nudt=$(awk -v c="$coll" -v dt="$dt" 'BEGIN {printf "%.4f", 2 * c / (4000 * 2000 / dt)}')
  printf "%-8s %-8s %-22s %-22s\n" "$dt" "$nudt" "$ta" "$tb"
done
echo "files: $out" >&2
