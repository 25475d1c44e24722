#!/usr/bin/env python3
"""The measurements of docs/fd-ratio-causes.md, regenerated: each section's numbers printed as
the page's tables (about an hour on 2 cores; trajectories in a temporary folder, deleted; the
EDMD panels write 16 GB at a time).

    python3 examples/fd-causes/run.py [--granfd build/bin/granfd] [--only 1,2,3,4] [--runs 300]

1. Fig. 2(a) in cells: the collective modes' sum against the measured Einstein excess.
2. EDMD with friction: the excess, μ by zero field and by drag (ξ → 0), the mode sum.
3. Homogeneous DSMC (the quickstart): T_E/T over --runs independent runs, against the same
   estimators on an elastic mixture under a heat bath (exactly 1) and at half the time step.
4. T_RC/T against the kick amplitude in Figs. 3(a), 5 (DSMC with cells) and 3(c), 3(d) (EDMD),
   extrapolated to ξ → 0 in ξ².
5. The finite-size series (cells and EDMD at ζ = 0, EDMD with friction) with bench/scan.py:
   tables, and plots into --figures (docs/figures by default).
"""
import argparse
import json
import math
import os
import shutil
import statistics
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))


def granfd_json(granfd, args):
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "a.json")
        subprocess.run([granfd, *args, "--json", out], check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        with open(out) as f:
            return json.load(f)


def simulate(granfd, scene, out, *sets):
    args = [granfd, "simulate", scene, "-o", out, "-q", "--overwrite"]
    for s in sets:
        args += ["--set", s]
    subprocess.run(args, check=True, stdout=subprocess.DEVNULL)
    folder = os.path.dirname(out)
    stem = os.path.basename(out)[:-3]
    return sorted(os.path.join(folder, f) for f in os.listdir(folder) if f.startswith(stem + ".r") or f == stem + ".h5")


def est(e):
    """value ± error with the error to two significant digits and the value to the same decimal."""
    if not e or e.get("error") is None:
        return "—"
    decimals = max(0, 1 - math.floor(math.log10(e["error"]))) if e["error"] > 0 else 4
    return f"{e['value']:.{decimals}f} ± {e['error']:.{decimals}f}"


def species(doc, name):
    return next(s for s in doc["species"] if s["name"] == name)


def predicted(doc, name):
    c = next((c for c in doc["checks"] if c["subject"] == name and "predicted_excess" in c), None)
    return c["predicted_excess"] if c else None


def excess(doc, name):
    e = species(doc, name)["einstein_ratio"]
    return {"value": e["value"] - 1, "error": e["error"]}


def section1(granfd, tmp):
    files = simulate(granfd, os.path.join(ROOT, "examples/paper/fig2a/scene.toml"), os.path.join(tmp, "f2a.h5"),
                     "realizations=8")
    base = ["analyze", *files, "--observables", "temperature,msd,mobility,currents"]
    four, sixteen = granfd_json(granfd, base), granfd_json(granfd, base + ["--modes", "16"])
    print("| | S_⊥(k_min) | predicted, n ≤ 4 | predicted, n ≤ 16 | measured T_E/T − 1 |\n|---|---|---|---|---|")
    S = four["series"]["transverse_current_spectrum"]
    for k, s in enumerate(("A", "B")):
        first = f"{S['value'][0]:.3g} ± {S['error'][0]:.2g}" if k == 0 else ""
        print(f"| {s} | {first} | {est(predicted(four, s))} | {est(predicted(sixteen, s))} | {est(excess(four, s))} |")


def section2(granfd, tmp):
    scene = os.path.join(HERE, "edmd-friction.toml")
    files = simulate(granfd, scene, os.path.join(tmp, "fr.h5"))
    base = ["analyze", *files, "--observables", "temperature,msd,mobility,currents", "--max-lag", "100"]
    four, sixteen = granfd_json(granfd, base), granfd_json(granfd, base + ["--modes", "16"])
    for f in files:
        os.remove(f)
    mu = {}
    for xi in ("0.02", "0.04"):
        files = simulate(granfd, os.path.join(HERE, "edmd-friction-drag.toml"), os.path.join(tmp, f"dr{xi}.h5"),
                         f"perturbation.drag.amplitude={xi}")
        doc = granfd_json(granfd, ["analyze", *files, "--observables", "temperature,msd,mobility", "--max-lag", "100"])
        mu[float(xi)] = species(doc, "A")["mobility"]
        for f in files:
            os.remove(f)
    (x1, m1), (x2, m2) = sorted(mu.items())  # μ(ξ) = μ0 + c ξ²
    w = x2 ** 2 / (x2 ** 2 - x1 ** 2)
    mu0 = {"value": w * m1["value"] + (1 - w) * m2["value"], "error": math.hypot(w * m1["error"], (1 - w) * m2["error"])}
    print("drag μ_A:", ", ".join(f"ξ = {x}: {est(m)}" for x, m in sorted(mu.items())), f"→ ξ → 0: {est(mu0)}")
    print("| | T_E/T − 1 measured | μ zero field | μ by drag, ξ → 0 | mode sum n ≤ 4 | n ≤ 16 |\n|---|---|---|---|---|---|")
    for s in ("A", "B"):
        print(f"| {s} | {est(excess(four, s))} | {est(species(four, s)['mobility'])} | {est(mu0) if s == 'A' else ''} "
              f"| {est(predicted(four, s))} | {est(predicted(sixteen, s))} |")
    S = four["series"]["transverse_current_spectrum"]["value"]
    print("S_⊥(n), n = 1…16:", " ".join(f"{x:.2f}" for x in sixteen["series"]["transverse_current_spectrum"]["value"]))


def mean_ratio(granfd, scene, runs, tmp):
    out = os.path.join(tmp, "cov.json")
    subprocess.run([sys.executable, os.path.join(ROOT, "bench/coverage.py"), "--granfd", granfd, "--scene", scene,
                    "--runs", str(runs), "--out", out], check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    with open(out) as f:
        doc = json.load(f)
    row = {}
    for s in ("A", "B"):
        xs = [r[f"einstein_ratio:{s}"][0] for r in doc["runs"] if f"einstein_ratio:{s}" in r]
        row[s] = {"value": statistics.mean(xs), "error": statistics.stdev(xs) / math.sqrt(len(xs))}
    return row


def section3(granfd, tmp, runs):
    quick = os.path.join(ROOT, "examples/quickstart/scene.toml")
    with open(quick) as f:
        text = f.read()
    variants = {"quickstart (α = 0.3/0.5/0.7, white noise, dt = 0.05)": quick}
    half = os.path.join(tmp, "half_dt.toml")
    with open(half, "w") as f:
        f.write(text.replace("dt = 0.05", "dt = 0.025"))
    variants["the same, dt = 0.025"] = half
    eq = os.path.join(tmp, "equilibrium.toml")
    with open(eq, "w") as f:
        f.write(text.replace("AA = 0.3", "AA = 1.0").replace("AB = 0.5", "AB = 1.0").replace("BB = 0.7", "BB = 1.0")
                .replace('kind = "white-noise"', 'kind = "heat-bath"').replace("xi0_squared = 0.01", "temperature = 0.4\ngamma = 0.05")
                .replace("zeta = 0.0\n", ""))
    variants["elastic, heat bath T_b = 0.4, γ = 0.05 (equilibrium: exactly 1)"] = eq
    print(f"| {runs} independent runs each | T_E,A/T_A | T_E,B/T_B |\n|---|---|---|")
    for name, scene in variants.items():
        row = mean_ratio(granfd, scene, runs, tmp)
        print(f"| {name} | {est(row['A'])} | {est(row['B'])} |", flush=True)


def section4(granfd, tmp):
    for panel, amplitudes in (("fig3a", ["0.025", "0.05", "0.1"]), ("fig5", ["0.025", "0.05", "0.1"]),
                              ("fig3c", ["0.05", "0.1", "0.2"]), ("fig3d", ["0.05", "0.1", "0.2"])):
        print(f"### {panel}\n")
        amplitude_series(granfd, tmp, panel, amplitudes)


def amplitude_series(granfd, tmp, panel, amplitudes):
    rows = []
    for xi in amplitudes:
        files = simulate(granfd, os.path.join(ROOT, f"examples/paper/{panel}/scene.toml"), os.path.join(tmp, f"k{xi}.h5"),
                         "realizations=64", f"perturbation.kick.amplitude={xi}")
        doc = granfd_json(granfd, ["analyze", *files, "--observables", "temperature,response"])
        rows.append((float(xi), species(doc, "A")["rc_ratio"], species(doc, "B")["rc_ratio"]))
        for f in files:
            os.remove(f)
    print("| ξ | T_RC,A/T_A | T_RC,B/T_B |\n|---|---|---|")
    for xi, a, b in rows:
        print(f"| {xi} | {est(a)} | {est(b)} |")
    for k, s in ((1, "A"), (2, "B")):  # weighted least squares in ξ²
        w = [1 / r[k]["error"] ** 2 for r in rows]
        x = [r[0] ** 2 for r in rows]
        y = [r[k]["value"] for r in rows]
        S, Sx, Sy = sum(w), sum(wi * xi for wi, xi in zip(w, x)), sum(wi * yi for wi, yi in zip(w, y))
        Sxx, Sxy = sum(wi * xi * xi for wi, xi in zip(w, x)), sum(wi * xi * yi for wi, xi, yi in zip(w, x, y))
        det = S * Sxx - Sx * Sx
        a0, e0 = (Sxx * Sy - Sx * Sxy) / det, math.sqrt(Sxx / det)
        print(f"{s}: T_RC/T at ξ → 0 (linear in ξ²) = {est({'value': a0, 'error': e0})}")


def section5(granfd, tmp, figures):
    numbers = "einstein_excess:A,predicted_excess:A,einstein_excess:B,predicted_excess:B"
    series = [
        ("cells", os.path.join(ROOT, "examples/paper/fig2a/scene.toml"), "125,500,2000", ["realizations=8"],
         "--observables temperature,msd,mobility,currents --modes 8", "L=50,100,200"),
        ("edmd", os.path.join(HERE, "edmd-friction.toml"), "250,1000,4000", ["thermostat.zeta=0.0"],
         "--observables temperature,msd,mobility,currents --modes 8 --max-lag 100", "L=62.7,125.3,250.7"),
        ("edmd-friction", os.path.join(HERE, "edmd-friction.toml"), "250,1000,4000", [],
         "--observables temperature,msd,mobility,currents --modes 8 --max-lag 100", "L=62.7,125.3,250.7"),
    ]
    for name, scene, counts, sets, analyze, x in series:
        out = os.path.join(tmp, "scan-" + name)
        args = [sys.executable, os.path.join(ROOT, "bench/scan.py"), "--granfd", granfd, "--scene", scene,
                "--vary", "species.0.count=" + counts, "--vary", "species.1.count=" + counts, "--analyze", analyze,
                "--numbers", numbers, "--x", x, "--out", out]
        for s in sets:
            args += ["--set", s]
        subprocess.run(args, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        print(f"### {name}\n")
        with open(os.path.join(out, "scan.md")) as f:
            print(f.read().split("\n\n", 1)[1])
        if os.path.exists(os.path.join(out, "scan.png")):
            os.makedirs(figures, exist_ok=True)
            shutil.copy(os.path.join(out, "scan.png"), os.path.join(figures, f"finite-size-{name}.png"))


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--granfd", default=os.path.join(ROOT, "build", "bin", "granfd"))
    p.add_argument("--only", default="1,2,3,4,5")
    p.add_argument("--runs", type=int, default=300)
    p.add_argument("--figures", default=os.path.join(ROOT, "docs", "figures"))
    a = p.parse_args()
    with tempfile.TemporaryDirectory(prefix="granfd-fd-causes-") as tmp:
        for k in a.only.split(","):
            print(f"\n## section {k}\n", flush=True)
            {"1": lambda: section1(a.granfd, tmp), "2": lambda: section2(a.granfd, tmp),
             "3": lambda: section3(a.granfd, tmp, a.runs), "4": lambda: section4(a.granfd, tmp),
             "5": lambda: section5(a.granfd, tmp, a.figures)}[k]()


if __name__ == "__main__":
    main()
