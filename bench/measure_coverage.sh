#!/usr/bin/env bash
# The coverage of granfd measure's error bars under its stopping rule (docs/work-precision.md):
# RUNS measures of T_B/T_A to ±0.1 % on the quickstart (temperature only), seeds 1 … RUNS; prints
# seed, value, error, realizations and wall seconds of each, then the spread against the mean
# printed error. About 15 s per measure on 2 cores. Usage: [JOBS=n] bench/measure_coverage.sh [RUNS]
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
granfd="${GRANFD:-$root/build/bin/granfd}"
runs="${1:-20}"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
for seed in $(seq 1 "$runs"); do
  "$granfd" measure "$root/examples/quickstart/scene.toml" --set seed="$seed" --set 'measurements=["temperature"]' \
    --target temperature_ratio=0.001 --max-time 120 --jobs "${JOBS:-2}" -q -o "$work/m$seed" > /dev/null
  python3 - "$work/m$seed/measure.json" "$seed" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
b = [s for s in d["species"] if s["name"] == "B"][0]["temperature_ratio"]
print(sys.argv[2], b["value"], b["error"], d["measure"]["realizations"], d["measure"]["wall_seconds"])
PY
  rm -rf "$work/m$seed"
done | tee "$work/rows.txt"
python3 - "$work/rows.txt" <<'PY'
import math, statistics as st, sys
rows = [l.split() for l in open(sys.argv[1]) if l.strip()]
v = [float(r[1]) for r in rows]; e = [float(r[2]) for r in rows]
m, sd = st.mean(v), st.stdev(v)
print("printed/spread = %.2f ± %.2f; %d of %d within their error of the mean" %
      (st.mean(e) / sd, 1 / math.sqrt(2 * (len(v) - 1)), sum(abs(x - m) <= y for x, y in zip(v, e)), len(v)))
PY
