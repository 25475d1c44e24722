#!/usr/bin/env python3
"""Coverage of granfd's error bars over independent runs: does value ± error hold the reference
as often as a standard error should (68.3 %), and is the printed error the spread it claims?

    python3 bench/coverage.py [--granfd build/bin/granfd] [--scene examples/quickstart/scene.toml]
                              [--runs 200] [--jobs 2] [--out coverage.json]

Each run is one realization of the scene (its own seed: realization r of `--runs`), analysed
alone, as a user analyses one run; its trajectory is deleted once analysed (disk: `--jobs`
trajectories at a time). The reference of each number is the mean over all runs (its own error
is the spread / √runs, small beside one run's). Printed: per number, the coverage (share of runs
whose interval holds the reference, with its binomial error), and the mean printed error over
the runs' spread (1 when the error bars are right). About 1.5 s a run for the quickstart on 2
cores. Reported in docs/work-precision.md ("Coverage").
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

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

NUMBERS = ["temperature", "temperature_ratio", "diffusion", "mobility", "einstein_temperature", "einstein_ratio",
           "rc_temperature", "rc_ratio"]
GLOBAL = ["temperature", "diffusion", "mobility", "einstein_temperature", "einstein_prediction"]


def independent(value, *relative):
    """The error of a ratio propagated as if its inputs were independent (granfd before 2026-12-18)."""
    return abs(value) * math.sqrt(sum(r * r for r in relative))


def numbers_of(doc):
    out = {}
    for sp in doc["species"]:
        for key in NUMBERS:
            e = sp.get(key)
            if e and e.get("value") is not None and e.get("error") is not None:
                out[f"{key}:{sp['name']}"] = (e["value"], e["error"], "warning" in e)
    for key in GLOBAL:
        e = doc["global"].get(key)
        if e and e.get("value") is not None and e.get("error") is not None:
            out[f"global.{key}"] = (e["value"], e["error"], "warning" in e)
    # R_s at lag 0, whose exact value is 1/(2 m_s) (runs with kicks): the reference is exact.
    for sp in doc["species"]:
        curve = doc.get("series", {}).get("response_" + sp["name"])
        if curve and curve["value"] and curve["error"][0] is not None:
            out[f"response(0):{sp['name']} (exact 1/(2m))"] = (curve["value"][0], curve["error"][0], False,
                                                              0.5 / sp["mass"])
    # The same ratios with their errors propagated as independent: what the joint jackknife replaced.
    rel = lambda e: e["error"] / abs(e["value"])
    for sp in doc["species"]:
        d, m, t, te = sp.get("diffusion"), sp.get("mobility"), sp.get("temperature"), sp.get("einstein_ratio")
        if d and m and t and te and None not in (d["error"], m["error"], t["error"]):
            out[f"einstein_ratio:{sp['name']} (independent)"] = (te["value"], independent(te["value"], rel(d), rel(m),
                                                                                            rel(t)), "warning" in te)
    g = doc["global"]
    if g.get("diffusion") and g.get("mobility") and g.get("einstein_temperature"):
        out["global.einstein_temperature (independent)"] = (
            g["einstein_temperature"]["value"],
            independent(g["einstein_temperature"]["value"], rel(g["diffusion"]), rel(g["mobility"])),
            "warning" in g["einstein_temperature"])
    return out


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--granfd", default=os.path.join(ROOT, "build", "bin", "granfd"))
    p.add_argument("--scene", default=os.path.join(ROOT, "examples", "quickstart", "scene.toml"))
    p.add_argument("--runs", type=int, default=200)
    p.add_argument("--jobs", type=int, default=2)
    p.add_argument("--out", default=None, help="write every run's numbers and the table as JSON")
    p.add_argument("--analyze", default="", help="extra analyze options, one string")
    p.add_argument("--doc", default=None, help="write the table as a Markdown page (docs/coverage.md)")
    o = p.parse_args()
    work = tempfile.mkdtemp(prefix="granfd-coverage-")
    runs = []
    try:
        for first in range(0, o.runs, o.jobs):
            last = min(first + o.jobs, o.runs)
            out = os.path.join(work, "run.h5")
            subprocess.run([o.granfd, "simulate", o.scene, "-o", out, "-q", "--overwrite", "--set",
                            f"realizations={o.runs}", "--realizations", f"{first}:{last}", "--jobs", str(o.jobs),
                            "--set", "realizations=%d" % o.runs], check=True, stdout=subprocess.DEVNULL)
            for r in range(first, last):
                path = os.path.join(work, f"run.r{r:04d}.h5")
                done = subprocess.run([o.granfd, "analyze", path, "--json", "-", *o.analyze.split()],
                                      capture_output=True, text=True, check=True)
                runs.append(numbers_of(json.loads(done.stdout)))
                os.remove(path)
            print(f"\r{len(runs)} runs", end="", file=sys.stderr, flush=True)
        print(file=sys.stderr)
    finally:
        shutil.rmtree(work, ignore_errors=True)
    keys = [k for k in runs[0] if all(k in r for r in runs)]
    table = []
    for k in keys:
        values = [r[k][0] for r in runs]
        errors = [r[k][1] for r in runs]
        flagged = sum(1 for r in runs if r[k][2])
        exact = [r[k][3] for r in runs if len(r[k]) > 3]
        ref = exact[0] if exact else statistics.fmean(values)
        spread = statistics.stdev(values)
        covered = sum(1 for v, e in zip(values, errors) if abs(v - ref) <= e) / len(runs)
        table.append({"number": k, "runs": len(runs), "reference": ref, "spread": spread,
                      "coverage": covered, "coverage_error": math.sqrt(covered * (1 - covered) / len(runs)),
                      "printed_over_spread": statistics.fmean(errors) / spread if spread > 0 else float("nan"),
                      "flagged": flagged})
    lines = ["| number | coverage (nominal 68.3 %) | printed error / spread | flagged | runs |", "|---|---|---|---|---|"]
    for t in table:
        lines.append(f"| {t['number']} | {100 * t['coverage']:.0f} ± {100 * t['coverage_error']:.0f} % | "
                     f"{t['printed_over_spread']:.2f} | {t['flagged']} | {t['runs']} |")
    print("\n".join(lines))
    if o.doc:
        # One section per scene, between markers: a run for one scene rewrites its own section only.
        version = subprocess.run([o.granfd, "--version"], capture_output=True, text=True).stdout.strip()
        scene = os.path.relpath(o.scene, ROOT)
        command = f"python3 bench/coverage.py --scene {scene} --runs {o.runs} --doc docs/coverage.md"
        section = (f"<!-- scene: {scene} -->\n## {scene}\n\n`{command}` ({version}"
                   + (f", analyze {o.analyze}" if o.analyze else "") + f"): {o.runs} runs.\n\n"
                   + "\n".join(lines) + "\n<!-- end scene -->\n")
        head = """# Coverage of the error bars

Generated by `bench/coverage.py`: independent runs of a scene (realization r has its own random
streams), each analysed alone, as a user analyses one run. Coverage is the share of runs whose
printed interval value ± error holds the reference — the mean over the runs (its own error is the
spread/√runs), or the exact value where there is one (R_s(0) = 1/(2m_s)) — with its binomial
standard error; nominal 68.3 %. Printed error / spread is the mean printed error over the runs'
standard deviation: 1 when the error bars are right, above 1 too wide (CPU wasted on a target),
below 1 too narrow (a wrong claim). "(independent)" rows are the same ratios with their inputs'
errors propagated as if independent, as before the joint jackknife (docs/observables.md "Error bars").
"flagged" counts the runs whose number carries a warning.

"""
        sections = {}
        if os.path.exists(o.doc):
            text = open(o.doc).read()
            for part in text.split("<!-- scene: ")[1:]:
                name = part.split(" -->", 1)[0]
                sections[name] = "<!-- scene: " + part.split("<!-- end scene -->", 1)[0] + "<!-- end scene -->\n"
        sections[scene] = section
        with open(o.doc, "w") as f:
            f.write(head + "\n".join(sections[k] for k in sorted(sections)))
    if o.out:
        with open(o.out, "w") as f:
            json.dump({"table": table, "runs": runs}, f, indent=1)


if __name__ == "__main__":
    main()
