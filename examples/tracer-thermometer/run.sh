#!/usr/bin/env bash
# The paper's Fig. 6 cases A–D: scene.toml (case B) with the tracer's mass, restitution and
# coupling changed; prints the gas's and the tracer's temperatures, their ratio beside the
# Gaussian theory's and the paper's, and the tracer's Einstein temperature D/μ.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
granfd="${GRANFD:-$here/../../build/bin/granfd}"
out="${OUT:-$(cd "$here/../.." && pwd)/out/tracer-thermometer}"  # git-ignored; printed at the end
mkdir -p "$out"
# case  m_tracer  alpha  alpha_tracer  coupled  paper: T_g  T_tracer
cases="A 1 0.9 0.4 true 0.86 0.70
B 1 0.9 0.4 false 0.86 0.46
C 7 0.7 0.7 false 0.74 0.60
D 4 0.7 0.7 false 0.74 0.57"
printf "%-4s %-3s %-5s %-6s %-7s | %-19s %-19s %-17s %-7s %-6s | %-17s %-15s\n" case m_t alpha alpha_t coupled \
  T_gas T_tracer T_tracer/T_gas theory paper T_Einstein T_Einstein/T_tr
while read -r name mass alpha alpha_t coupled paper_g paper_t; do
  "$granfd" simulate "$here/scene.toml" -o "$out/case_$name.h5" -q --overwrite \
    --set species.1.mass="$mass" --set species.1.coupled="$coupled" \
    --set restitution.gas-gas="$alpha" --set restitution.gas-tracer="$alpha_t" > /dev/null
  # A single particle's MSD has few independent samples at long lags: fit D over τ ≤ 200.
  "$granfd" analyze "$out/case_$name.r*.h5" --max-lag 200 > "$out/case_$name.txt"
  awk -v name="$name" -v mass="$mass" -v alpha="$alpha" -v alpha_t="$alpha_t" -v coupled="$coupled" \
      -v paper="$(awk -v g="$paper_g" -v t="$paper_t" 'BEGIN {printf "%.2f", t / g}')" '
    $1 == "gas" { tg = $4; eg = $6; theory_g = $NF }
    $1 == "tracer" { tt = $4; et = $6; te = $13; ete = $15; ratio_e = $16; eratio_e = $18; theory_t = $NF }
    END {
      r = tt / tg; er = r * sqrt((et / tt) ^ 2 + (eg / tg) ^ 2)
      printf "%-4s %-3s %-5s %-6s %-7s | %-19s %-19s %-17s %-7.3f %-6s | %-17s %-15s\n", name, mass, alpha, alpha_t,
        coupled, tg " ± " eg, tt " ± " et, sprintf("%.3f ± %.3f", r, er), theory_t / theory_g, paper,
        te " ± " ete, ratio_e " ± " eratio_e
    }' "$out/case_$name.txt"
done <<< "$cases"
echo "files ($(du -sh "$out" | cut -f1), 32 runs): $out" >&2
