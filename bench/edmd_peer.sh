#!/usr/bin/env bash
# granfd's event-driven MD against the best open code, side by side (issue "EDMD at ×2.5"):
# Smallenburg's cell-list EDMD made 2-D (a folder given on the command line, e.g. the shared
# ../shared/peers/smallenburg-edmd-2d; its code is not copied here), built with gcc -O3
# -march=native, and granfd on the matched scene of that folder (scene_<N>.toml), in interleaved
# pairs pinned to one core. Per run: production collisions over the whole process' CPU time (user
# + sys; setup and the 1 % of equilibration count on both sides). Prints each pair and the median
# ratio granfd/peer. Usage: bench/edmd_peer.sh PEER_DIR [N = 5000 | 100000 | 1000000] [PAIRS = 5]
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
granfd="${GRANFD:-$root/build/bin/granfd}"
peer="$(cd "${1:?usage: bench/edmd_peer.sh PEER_DIR [N] [PAIRS]}" && pwd)"
n="${2:-5000}"
pairs="${3:-5}"
case "$n" in
  5000) maxcel=200 ends="20 2020" ;;
  100000) maxcel=886 ends="20 120" ;;
  1000000) maxcel=2802 ends="5 15" ;;
  *) echo "edmd_peer.sh: N = $n is not one of 5000, 100000, 1000000 (the peer's matched scenes)" >&2; exit 2 ;;
esac
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
gcc -O3 -march=native -Wall "$peer/md2d.c" -o "$work/md2d" -DMAXCEL="$maxcel" -lm
python3 "$peer/mkinit.py" "$n" 0.1 "$work/init.sph" > /dev/null
cpu() { awk '{print $1 + $2}' "$work/time"; }
echo "pair  peer_Mcoll_per_cpu_s  granfd_Mcoll_per_cpu_s  ratio"
for k in $(seq 1 "$pairs"); do
  # shellcheck disable=SC2086  # $ends is two words
  # In the work folder: the peer writes its snapshots and pressure logs where it runs.
  (cd "$work" && /usr/bin/time -f "%U %S" -o "$work/time" taskset -c 0 "$work/md2d" "$work/init.sph" $ends > "$work/peer.out")
  peer_rate=$(awk -v cpu="$(cpu)" '{for (i = 1; i <= NF; ++i) if ($i ~ /^coll_prod=/) {split($i, a, "="); printf "%.4f", a[2] / cpu / 1e6}}' "$work/peer.out")
  /usr/bin/time -f "%U %S" -o "$work/time" taskset -c 0 "$granfd" simulate -q --overwrite "$peer/scene_$n.toml" -o "$work/g.h5" > "$work/g.out"
  granfd_rate=$(awk -v cpu="$(cpu)" '/collisions:/ {printf "%.4f", $2 / cpu / 1e6}' "$work/g.out")
  echo "$k  $peer_rate  $granfd_rate  $(awk -v a="$granfd_rate" -v b="$peer_rate" 'BEGIN {printf "%.3f", a / b}')"
done | tee "$work/pairs.txt"
sort -k4 -n "$work/pairs.txt" | awk '{r[NR] = $4} END {printf "median ratio granfd/peer at N = '"$n"': %.3f (%d pairs)\n", (NR % 2 ? r[(NR + 1) / 2] : (r[NR / 2] + r[NR / 2 + 1]) / 2), NR}'
