#!/usr/bin/env python3
"""A parameter series of a scene: for each value (or tuple of values, zipped across --vary), the
scene's realizations are simulated and analysed as one ensemble, and the chosen numbers written
as a Markdown table with their error bars, and a plot of each against the first varied key.

    python3 bench/scan.py --scene examples/paper/fig2a/scene.toml \\
        --vary species.0.count=125,250,500 --vary species.1.count=125,250,500 \\
        --set realizations=8 --analyze "--observables temperature,msd,mobility,currents" \\
        --numbers einstein_ratio:A,einstein_ratio:B,predicted_excess:A --out scan-N

    --vary KEY=v1,v2,…    a scene key (as `simulate --set`) and its values; several --vary are
                          zipped (equal lengths): one run per position
    --set KEY=VALUE       fixed overrides for every point (realizations=8, time.production=…)
    --analyze "…"         options of `granfd analyze` (one string)
    --numbers a,b,…       quantity:species (temperature:A, einstein_ratio:B, mobility:global),
                          predicted_excess:S (the collective modes' sum, needs currents) beside
                          einstein_excess:S (the measured T_E/T − 1), or
                          S_perp(k_min) (the first transverse current spectrum value)
    --out DIR             where the runs (deleted once analysed unless --keep), scan.md, scan.json
                          and scan.png go
    --x NAME=x1,x2,…      plot against these values instead of the first varied key's (the box
                          side L for a series in N at fixed density)

Each point's numbers are the ensemble's, error bars over its realizations. Used by
docs/fd-ratio-causes.md. Needs Debian's python3 (matplotlib for the plot; the table without it).
"""
import argparse
import json
import os
import shutil
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def number(doc, name):
    """(value, error) of one name in an analysis JSON, or None."""
    if name == "S_perp(k_min)":
        s = doc["series"].get("transverse_current_spectrum")
        return (s["value"][0], s["error"][0]) if s else None
    quantity, _, subject = name.partition(":")
    if quantity == "einstein_excess":  # T_E/T − 1, beside predicted_excess
        x = number(doc, "einstein_ratio:" + subject)
        return None if x is None else (x[0] - 1, x[1])
    if quantity == "predicted_excess":
        for c in doc["checks"]:
            if c["subject"] == subject and c["relation"] == "D/mu = T" and "predicted_excess" in c:
                e = c["predicted_excess"]
                return e["value"], e["error"]
        return None
    if subject == "global":
        e = doc["global"].get(quantity)
    else:
        e = next((s.get(quantity) for s in doc["species"] if s["name"] == subject), None)
    return (e["value"], e["error"]) if e and e.get("error") is not None else None


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--granfd", default=os.path.join(ROOT, "build", "bin", "granfd"))
    p.add_argument("--scene", required=True)
    p.add_argument("--vary", action="append", required=True)
    p.add_argument("--set", action="append", default=[])
    p.add_argument("--analyze", default="")
    p.add_argument("--numbers", required=True)
    p.add_argument("--out", required=True)
    p.add_argument("--jobs", type=int, default=None)
    p.add_argument("--keep", action="store_true", help="keep the trajectories")
    p.add_argument("--reuse", action="store_true", help="take a point's earlier analysis.json instead of running it")
    p.add_argument("--x", default=None, help="NAME=x1,x2,…: the plot's abscissa")
    a = p.parse_args()
    keys, columns = [], []
    for v in a.vary:
        key, _, values = v.partition("=")
        keys.append(key)
        columns.append(values.split(","))
    if len({len(c) for c in columns}) != 1:
        sys.exit("scan: every --vary needs the same number of values")
    names = a.numbers.split(",")
    os.makedirs(a.out, exist_ok=True)
    points = []
    for values in zip(*columns):
        tag = "_".join(f"{k.replace('.', '-')}={v}" for k, v in zip(keys, values))
        run_dir = os.path.join(a.out, tag)
        os.makedirs(run_dir, exist_ok=True)
        out = os.path.join(run_dir, "analysis.json")
        if a.reuse and os.path.exists(out):
            with open(out) as f:
                doc = json.load(f)
            points.append({"values": dict(zip(keys, values)), "numbers": {n: number(doc, n) for n in names}})
            continue
        sets = [f"{k}={v}" for k, v in zip(keys, values)] + a.set
        cmd = [a.granfd, "simulate", a.scene, "-o", os.path.join(run_dir, "run.h5"), "-q", "--overwrite"]
        for s in sets:
            cmd += ["--set", s]
        if a.jobs:
            cmd += ["--jobs", str(a.jobs)]
        subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
        files = sorted(os.path.join(run_dir, f) for f in os.listdir(run_dir) if f.endswith(".h5"))
        subprocess.run([a.granfd, "analyze", *files, *a.analyze.split(), "--json", out, "--overwrite"], check=True,
                       stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        with open(out) as f:
            doc = json.load(f)
        points.append({"values": dict(zip(keys, values)), "numbers": {n: number(doc, n) for n in names}})
        if not a.keep:
            for f in files:
                os.remove(f)
        print(tag, {n: points[-1]["numbers"][n] for n in names}, flush=True)
    with open(os.path.join(a.out, "scan.json"), "w") as f:
        json.dump({"scene": a.scene, "set": a.set, "analyze": a.analyze, "points": points}, f, indent=1)
    fmt = lambda x: "—" if x is None else f"{x[0]:.4g} ± {x[1]:.2g}"
    lines = ["| " + " | ".join(keys + names) + " |", "|" + "---|" * (len(keys) + len(names))]
    for pt in points:
        lines.append("| " + " | ".join([pt["values"][k] for k in keys] + [fmt(pt["numbers"][n]) for n in names]) + " |")
    table = "\n".join(lines) + "\n"
    with open(os.path.join(a.out, "scan.md"), "w") as f:
        f.write(f"`{' '.join(sys.argv)}`\n\n" + table)
    print(table)
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return
    fig, ax = plt.subplots(figsize=(5, 4))
    x_name, x = keys[0], [float(pt["values"][keys[0]]) for pt in points]
    if a.x:
        x_name, _, values = a.x.partition("=")
        x = [float(v) for v in values.split(",")]
        if len(x) != len(points):
            sys.exit("scan: --x needs one value per point")
    # One colour per subject (species), one line style per quantity: measured beside predicted.
    subjects = list(dict.fromkeys(n.partition(":")[2] for n in names))
    quantities = list(dict.fromkeys(n.partition(":")[0] for n in names))
    for n in names:
        quantity, _, subject = n.partition(":")
        ys = [pt["numbers"][n] for pt in points]
        ok = [i for i, y in enumerate(ys) if y is not None]
        ax.errorbar([x[i] for i in ok], [ys[i][0] for i in ok], yerr=[ys[i][1] for i in ok], capsize=3, label=n,
                    color=f"C{subjects.index(subject) % 10}", ls=["-", "--", ":", "-."][quantities.index(quantity) % 4],
                    marker="os^v"[quantities.index(quantity) % 4])
    ax.set_xlabel(x_name)
    ax.legend()
    fig.tight_layout()
    fig.savefig(os.path.join(a.out, "scan.png"), dpi=100)


if __name__ == "__main__":
    main()
