#!/usr/bin/env python3
"""Work against precision, and bias against parameters, for granfd's engines and estimators.

    python3 bench/work_precision.py [--granfd build/bin/granfd] [--replicas 8] [--quick]
                                    [--only precision|bias] [--out docs]

Writes docs/work-precision.md (tables) and docs/work-precision/*.png (log-log plots, gnuplot).

Precision: for each engine (dsmc-homogeneous, dsmc-cells, edmd) a base scene is run at three
run lengths, each as `replicas` independent realizations (seeds 1 … replicas), every file analysed
alone. The error of a number is the spread (standard deviation) of its values over the replicas,
not the printed error bar; the printed bars are checked against that spread (their mean over the
replicas divided by the spread: 1 when they are right; with 8 replicas the spread itself is
known to ±27 %). CPU seconds are the user + system time of simulate and analyze (children's
rusage). K = relative spread × √(CPU s) is the constant of the 1/√t law: the CPU seconds a
relative error ε costs are (K/ε)².

Bias: a parameter is varied with everything else fixed, each value as an ensemble of replicas
(mean ± standard error over them), against the value at the finest or smallest setting.

Only the Python standard library and gnuplot. Files are deleted once analysed.
"""
import argparse
import json
import math
import os
import resource
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)

MIXTURE = """
[[species]]
name = "A"
count = {na}
mass = 1.0

[[species]]
name = "B"
count = {nb}
mass = 3.0

[restitution]
AA = {aa}
AB = {ab}
BB = {bb}
"""

# The quickstart mixture (Fig. 1(a)): α = 0.3/0.5/0.7, m_B = 3, x_A = 1/2, random kicks.
DSMC = """method = "{method}"
dimension = 2
seed = 1
measurements = ["temperature", "msd", "mobility", "zero-field-mobility"]

[box]
number_density = 0.1
""" + MIXTURE + """
[thermostat]
kind = "white-noise"
xi0_squared = 0.01

[time]
dt = 0.05
equilibration = 200.0
production = 2000.0

[output]
interval = 1.0

[perturbation.drag]
amplitude = 0.01
tagged = 100
segment = 200.0
"""

# examples/md-mixture (Fig. 3(c)): α = 0.7/0.8/0.9, φ = 0.1, with kicks for R and C and a drag.
EDMD = """method = "edmd"
dimension = 2
seed = 1
measurements = ["temperature", "msd", "mobility", "zero-field-mobility", "response"]

[box]
packing_fraction = 0.1
""" + MIXTURE + """
[thermostat]
kind = "white-noise"
xi0_squared = 0.05

[time]
dt = 0.05
equilibration = 20.0
production = 400.0

[output]
interval = 0.1

[perturbation.drag]
amplitude = 0.05
tagged = 200
segment = 20.0

[perturbation.kick]
amplitude = 0.1
mode = 4
interval = 2.0
"""


def scene_text(engine, n=1000):
    if engine == "edmd":
        return EDMD.format(na=n, nb=n, aa=0.7, ab=0.8, bb=0.9)
    return DSMC.format(method=engine, na=n // 2, nb=n // 2, aa=0.3, ab=0.5, bb=0.7)


def cpu_children():
    u = resource.getrusage(resource.RUSAGE_CHILDREN)
    return u.ru_utime + u.ru_stime


class Runner:
    def __init__(self, granfd, work):
        self.granfd = granfd
        self.work = work
        self.count = 0

    def run(self, scene, overrides, analyses):
        """Simulates `scene` with --set overrides, runs each analysis (a list of extra arguments),
        returns ([json, …], CPU seconds of simulate, [CPU seconds of each analysis])."""
        self.count += 1
        path = os.path.join(self.work, "scene.toml")
        with open(path, "w") as f:
            f.write(scene)
        h5 = os.path.join(self.work, "run.h5")
        cmd = [self.granfd, "simulate", "-q", "--overwrite", path, "-o", h5]
        for o in overrides:
            cmd += ["--set", o]
        before = cpu_children()
        subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
        sim_cpu = cpu_children() - before
        results, costs = [], []
        for extra in analyses:
            before = cpu_children()
            out = subprocess.run([self.granfd, "analyze", h5, "--json", "-"] + extra, check=True,
                                 stdout=subprocess.PIPE, stderr=subprocess.DEVNULL).stdout
            costs.append(cpu_children() - before)
            results.append(json.loads(out))
        os.remove(h5)
        return results, sim_cpu, costs


def species(js, name):
    for s in js["species"]:
        if s["name"] == name:
            return s
    raise KeyError(name)


def value(e):
    return None if e is None or e.get("value") is None else e["value"]


def error(e):
    return None if e is None or e.get("error") is None else e["error"]


def check_sigmas(js, subject, relation):
    for c in js["checks"]:
        if c["subject"] == subject and c["relation"] == relation:
            return c["sigmas"]
    return None


# The observables of the precision table: (label, estimator, function of one JSON → (value, error)).
def observables(engine):
    out = [
        ("T_B/T_A", "linearised series", lambda j: pair(species(j, "B").get("temperature_ratio"))),
        ("D_A", "FFT MSD", lambda j: pair(species(j, "A")["diffusion"])),
        ("D_B", "FFT MSD", lambda j: pair(species(j, "B")["diffusion"])),
    ]
    for method in ("zero-field", "drag"):
        m = method
        out += [
            ("mu_A", m, lambda j, m=m: pair(species(j[m], "A")["mobility"])),
            ("mu_B", m, lambda j, m=m: pair(species(j[m], "B")["mobility"])),
            ("T_E,A/T_A", m, lambda j, m=m: pair(species(j[m], "A")["einstein_ratio"])),
            ("T_E,B/T_B", m, lambda j, m=m: pair(species(j[m], "B")["einstein_ratio"])),
            ("global D/mu", m, lambda j, m=m: pair(j[m]["global"]["einstein_temperature"])),
        ]
    out += [("Eq. (global)", "from D_s, T_s", lambda j: pair(j["zero-field"]["global"]["einstein_prediction"]))]
    if engine == "edmd":
        out += [
            ("T_RC,A/T_A", "R over kicks", lambda j: pair(species(j, "A")["rc_ratio"])),
            ("T_RC,B/T_B", "R over kicks", lambda j: pair(species(j, "B")["rc_ratio"])),
        ]
    return out


def pair(e):
    return (value(e), error(e))


LENGTHS = {"dsmc-homogeneous": [500.0, 1000.0, 2000.0], "dsmc-cells": [500.0, 1000.0, 2000.0],
           "edmd": [800.0, 1600.0, 3200.0]}
# One estimand at every run length: the curves to a fixed longest lag, with 4 origin blocks (half
# a block of the shortest run reaches that lag, so no fit is flagged for it). With the default
# lags (a sixteenth of the window) a longer run buys longer lags instead of a smaller error, and
# in EDMD and DSMC with cells D_s and μ_s themselves drift with the window (the 2-D velocity
# correlations' long-time tail): the error would not fall as 1/√t.
ANALYSIS = {"dsmc-homogeneous": ["--max-lag", "60", "--blocks", "4"],
            "dsmc-cells": ["--max-lag", "60", "--blocks", "4"],
            "edmd": ["--max-lag", "100", "--blocks", "4"]}


ENGINES = ("dsmc-homogeneous", "dsmc-cells", "edmd")


def precision(runner, replicas, quick, engines=ENGINES):
    rows = {}  # engine → list of (observable, estimator, length, mean, spread, mean printed error, cpu)
    global_sigmas = {}
    for engine in engines:
        lengths = LENGTHS[engine][:2] if quick else LENGTHS[engine]
        obs = observables(engine)
        table = []
        for length in lengths:
            samples = {k: [] for k in range(len(obs))}
            cpus, sims = [], []
            sig = []
            for r in range(replicas):
                (auto, drag), sim_cpu, costs = runner.run(
                    scene_text(engine), ["seed=%d" % (r + 1), "time.production=%g" % length],
                    [["--mobility", "zero-field"] + ANALYSIS[engine], ["--mobility", "drag"] + ANALYSIS[engine]])
                j = dict(auto)
                j["zero-field"] = auto
                j["drag"] = drag
                sims.append(sim_cpu)
                # Each estimator's CPU: the simulation plus its own analysis.
                cpus.append((sim_cpu + costs[0], sim_cpu + costs[1]))
                for k, (_, _, f) in enumerate(obs):
                    samples[k].append(f(j))
                sig.append(check_sigmas(auto, "global", "D/mu = T"))
                print("%s L=%g replica %d: %.2f s CPU" % (engine, length, r + 1, sim_cpu + costs[0]), file=sys.stderr)
            for k, (name, est, _) in enumerate(obs):
                vals = [v for v, e in samples[k] if v is not None]
                errs = [e for v, e in samples[k] if e is not None]
                if len(vals) < 2:
                    continue
                cpu = statistics.mean(c[1] if est == "drag" else c[0] for c in cpus)
                table.append((name, est, length, statistics.mean(vals), statistics.stdev(vals),
                              statistics.mean(errs) if errs else float("nan"), cpu))
            good = [s for s in sig if s is not None]
            global_sigmas[(engine, length)] = (statistics.mean(good) if good else float("nan"), statistics.mean(sims))
        rows[engine] = table
    return rows, global_sigmas


def bias_runs(runner, replicas, scene, parameter, values, overrides, extract, analyses=(["--mobility", "zero-field"],)):
    """Mean ± standard error over replicas of each extracted number, at each value of parameter."""
    out = []
    for v in values:
        per = {}
        for r in range(replicas):
            js, _, _ = runner.run(scene, ["seed=%d" % (r + 101)] + overrides(v), [list(a) for a in analyses])
            for name, x in extract(js).items():
                if x is not None:
                    per.setdefault(name, []).append(x)
            print("bias %s = %s replica %d" % (parameter, v, r + 1), file=sys.stderr)
        out.append((v, {k: (statistics.mean(x), statistics.stdev(x) / math.sqrt(len(x)) if len(x) > 1 else float("nan"))
                        for k, x in per.items()}))
    return out


def without_drag(scene):
    i = scene.index("[perturbation.drag]")
    j = scene.find("\n[", i + 1)
    return scene[:i] + (scene[j + 1:] if j >= 0 else "")


def rc_scene():
    """md-mixture measuring only T_s and the response (no drag, no MSD or mobility)."""
    return without_drag(scene_text("edmd").replace(
        'measurements = ["temperature", "msd", "mobility", "zero-field-mobility", "response"]',
        'measurements = ["temperature", "response"]'))


def rc_ratios(js):
    return {"T_RC,A/T_A": value(species(js[0], "A")["rc_ratio"]),
            "T_RC,B/T_B": value(species(js[0], "B")["rc_ratio"])}


def bias(runner, replicas, quick):
    studies = []
    temp_only = lambda js: {"T_A": value(species(js[0], "A")["temperature"]),
                            "T_B/T_A": value(species(js[0], "B")["temperature_ratio"])}
    # DSMC time step (homogeneous): the collision and driving phases are split at dt.
    base = without_drag(scene_text("dsmc-homogeneous").replace(
        'measurements = ["temperature", "msd", "mobility", "zero-field-mobility"]', 'measurements = ["temperature"]'))
    studies.append(("DSMC time step dt (homogeneous; output every 1.0)", "dt",
                    bias_runs(runner, replicas, base, "dt", [0.2, 0.1, 0.05, 0.025],
                              lambda v: ["time.dt=%g" % v], temp_only, analyses=([],))))
    # DSMC cell size against homogeneous DSMC: cells of about 1, 2.5, 10 particles and the mean
    # free path (the default).
    cells = base.replace('method = "dsmc-homogeneous"', 'method = "dsmc-cells"')
    studies.append(("DSMC cell side (cells; n = 0.1, so a cell of side 3.16 holds one particle on average)",
                    "cell_size",
                    bias_runs(runner, replicas, cells, "cell_size", [3.16, 5.0, 10.0, 0.0],
                              lambda v: ["box.cell_size=%g" % v] if v > 0 else [], temp_only, analyses=([],))))
    studies.append(("homogeneous DSMC (reference for the cells)", "method",
                    bias_runs(runner, replicas, base, "method", ["dsmc-homogeneous"], lambda v: [], temp_only,
                              analyses=([],))))
    # Finite size (homogeneous DSMC).
    studies.append(("number of particles N (homogeneous DSMC)", "N",
                    bias_runs(runner, replicas, base, "N", [100, 400, 1000, 4000],
                              lambda v: ["species.0.count=%d" % (v // 2), "species.1.count=%d" % (v // 2)],
                              temp_only, analyses=([],))))
    # Drag amplitude against the zero-field mobility (ξ → 0 limit), quickstart mixture.
    drag_scene = scene_text("dsmc-homogeneous").replace(
        'measurements = ["temperature", "msd", "mobility", "zero-field-mobility"]', 'measurements = ["mobility"]')
    mob = lambda js: {"mu_A": value(species(js[0], "A")["mobility"]), "mu_B": value(species(js[0], "B")["mobility"])}
    studies.append(("drag amplitude xi (100 tagged per species, segments of 200), mu_s by the drag", "xi",
                    bias_runs(runner, replicas, drag_scene, "xi", [0.005, 0.02, 0.05, 0.1],
                              lambda v: ["perturbation.drag.amplitude=%g" % v], mob,
                              analyses=(["--mobility", "drag"],))))
    zf_scene = scene_text("dsmc-homogeneous").replace(
        'measurements = ["temperature", "msd", "mobility", "zero-field-mobility"]',
        'measurements = ["zero-field-mobility"]')
    studies.append(("zero field (xi = 0 exactly): the reference for the drag", "xi",
                    bias_runs(runner, replicas, without_drag(zf_scene), "xi", [0.0], lambda v: [], mob,
                              analyses=(["--mobility", "zero-field"],))))
    if not quick:
        # EDMD kick interval (the thermostat's dt) on md-mixture's temperatures.
        md = scene_text("edmd").replace(
            'measurements = ["temperature", "msd", "mobility", "zero-field-mobility", "response"]',
            'measurements = ["temperature"]')
        md = without_drag(md)
        md = md[:md.index("[perturbation.kick]")]
        studies.append(("EDMD thermostat kick interval dt (md-mixture, output every 0.5)", "dt",
                        bias_runs(runner, replicas, md, "dt", [0.5, 0.25, 0.05, 0.01],
                                  lambda v: ["time.dt=%g" % v, "output.interval=0.5"], temp_only,
                                  analyses=([],))))
        # Kick amplitude for R and C (md-mixture).
        studies.append(("kick amplitude xi of R and C (md-mixture, n_k = 4)", "xi",
                        bias_runs(runner, replicas, rc_scene(), "xi", [0.05, 0.1, 0.2, 0.4],
                                  lambda v: ["perturbation.kick.amplitude=%g" % v], rc_ratios)))
    return studies


def bias_perturbations(runner, replicas):
    """The drag's tagged count and segment length, and the staggered kick's mode n_k."""
    studies = []
    drag_scene = scene_text("dsmc-homogeneous").replace(
        'measurements = ["temperature", "msd", "mobility", "zero-field-mobility"]', 'measurements = ["mobility"]')
    drag_scene = drag_scene.replace("amplitude = 0.01", "amplitude = 0.02")
    mob = lambda js: {"mu_A": value(species(js[0], "A")["mobility"]), "mu_B": value(species(js[0], "B")["mobility"])}
    studies.append(("drag: tagged particles per species (xi = 0.02, segments of 200), mu_s by the drag", "tagged",
                    bias_runs(runner, replicas, drag_scene, "tagged", [25, 100, 400],
                              lambda v: ["perturbation.drag.tagged=%d" % v], mob,
                              analyses=(["--mobility", "drag"],))))
    studies.append(("drag: segment length (xi = 0.02, 100 tagged per species), mu_s by the drag", "segment",
                    bias_runs(runner, replicas, drag_scene, "segment", [50.0, 200.0, 1000.0],
                              lambda v: ["perturbation.drag.segment=%g" % v], mob,
                              analyses=(["--mobility", "drag"],))))
    studies.append(("staggered kick mode n_k (md-mixture, xi = 0.1; k = 2 pi n_k / L, L = 125)", "n_k",
                    bias_runs(runner, replicas, rc_scene(), "n_k", [1, 2, 4, 8],
                              lambda v: ["perturbation.kick.mode=%d" % v], rc_ratios)))
    return studies


def fmt(x, e=None):
    if x is None or (isinstance(x, float) and math.isnan(x)):
        return "-"
    if e is None or math.isnan(e) or e == 0:
        return "%.4g" % x
    digits = max(0, 1 - int(math.floor(math.log10(abs(e)))))
    return "%.*f ± %.*f" % (digits, x, digits, e)


def plots(rows, out_dir):
    if shutil.which("gnuplot") is None:
        return []
    made = []
    os.makedirs(out_dir, exist_ok=True)
    for engine, table in rows.items():
        series = {}
        for name, est, length, mean, spread, printed, cpu in table:
            if mean == 0:
                continue
            series.setdefault("%s (%s)" % (name, est), []).append((cpu, spread / abs(mean)))
        dat = os.path.join(out_dir, engine + ".dat")
        with open(dat, "w") as f:
            for label, pts in series.items():
                f.write('"%s"\n' % label)
                for cpu, rel in sorted(pts):
                    f.write("%g %g\n" % (cpu, rel))
                f.write("\n\n")
        png = os.path.join(out_dir, engine + ".png")
        gp = os.path.join(out_dir, engine + ".gp")
        with open(gp, "w") as f:
            f.write('set terminal pngcairo size 900,600\nset output "%s"\n' % os.path.basename(png))
            f.write("set logscale xy\nset xlabel 'CPU seconds per replica (simulate + analyze)'\n")
            f.write("set ylabel 'relative error (spread over replicas)'\nset key outside right\n")
            f.write("set title '%s: error against work (the dashed line: slope -1/2)'\n" % engine)
            f.write("plot for [i=0:%d] '%s' index i using 1:2 with linespoints title columnheader(1)"
                    % (len(series) - 1, os.path.basename(dat)))
            first = min(pts[0][0] for pts in series.values())
            f.write(", 0.05*sqrt(%g/x) dashtype 2 lc 'black' title 'slope -1/2'\n" % first)
        subprocess.run(["gnuplot", os.path.basename(gp)], cwd=out_dir, check=True)
        made.append(png)
    return made


def write_markdown(path, rows, global_sigmas, studies, replicas, args, seconds):
    lines = ["# Work against precision, and bias", "",
             "Regenerate with `python3 bench/work_precision.py` (about %.0f minutes on this machine; "
             "`--quick` for fewer lengths). Written %s by granfd `%s` on %s, %d replicas per point." %
             (seconds / 60, time.strftime("%Y-%m-%d"), args.run_version, os.uname().nodename, replicas), "",
             "Error = the spread (standard deviation) of the values over the replicas, not the printed error bar. "
             "`printed/spread` = the mean printed error bar over the spread (1 when the bars are right; the spread "
             "of 8 replicas is itself uncertain by ±27 %). CPU = user + system seconds per replica (simulate + "
             "that estimator's analysis). K = relative spread × √CPU: a relative error ε costs (K/ε)² CPU "
             "seconds. Engines' base scenes: `dsmc-*` the quickstart mixture (N = 1000, α = 0.3/0.5/0.7, "
             "m_B = 3, ξ0² = 0.01, dt = 0.05, output every 1.0, a drag of 0.01 on 100 particles per species in "
             "segments of 200, and the Malliavin weights); `edmd` examples/md-mixture (N = 2000, φ = 0.1, "
             "α = 0.7/0.8/0.9, output every 0.1, kicks ξ = 0.1 every 2.0 with n_k = 4, a drag of 0.05 on 200 "
             "particles per species in segments of 20). The mobility is measured both ways on the same files "
             "(`--mobility zero-field` and `--mobility drag`), with the curves to a fixed longest lag (60 for DSMC, "
             "100 for EDMD) and 4 origin blocks at every run length, so that each row is one estimand (with the "
             "default lags, a sixteenth of the window, a longer run buys longer lags rather than a smaller error).",
             ""]
    # The findings and the targets, written by hand from the run they quote (kept beside the script,
    # so that regenerating the tables keeps them; check them against the new tables).
    summary = os.path.join(HERE, "work_precision_summary.md")
    if os.path.exists(summary):
        with open(summary) as f:
            lines += [f.read().rstrip(), ""]
    for engine, table in rows.items():
        lines += ["## %s" % engine, "", "![%s](work-precision/%s.png)" % (engine, engine), "",
                  "| observable | estimator | production | mean | spread | relative | printed/spread | CPU s | K |",
                  "|---|---|---|---|---|---|---|---|---|"]
        for name, est, length, mean, spread, printed, cpu in table:
            rel = spread / abs(mean) if mean else float("nan")
            lines.append("| %s | %s | %g | %.5g | %.3g | %.3g %% | %.2f | %.2f | %.3g |" % (
                name, est, length, mean, spread, 100 * rel, printed / spread if spread else float("nan"), cpu,
                rel * math.sqrt(cpu)))
        lines += [""]
        lines += ["Global relation (D/mu = T, zero field): mean significance over the replicas "]
        for (e, length), (sig, sim) in global_sigmas.items():
            if e == engine:
                lines.append("- production %g: %.1f sigma per replica (%.2f CPU s of simulation)" % (length, sig, sim))
        lines += [""]
    if studies:
        lines += ["## Bias against parameters", "",
                  "Each value: mean ± standard error over %d replicas (seeds 101 …), everything else as in the base "
                  "scene." % replicas, ""]
        for title, parameter, result in studies:
            names = sorted({n for _, d in result for n in d})
            lines += ["### " + title, "", "| %s | %s |" % (parameter, " | ".join(names)),
                      "|---|" + "---|" * len(names)]
            for v, d in result:
                lines.append("| %s | %s |" % (v, " | ".join(fmt(*d[n]) if n in d else "-" for n in names)))
            lines += [""]
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")


def version(granfd):
    return subprocess.run([granfd, "--version"], stdout=subprocess.PIPE, text=True).stdout.split()[-1]


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--granfd", default=os.path.join(ROOT, "build", "bin", "granfd"))
    p.add_argument("--replicas", type=int, default=8)
    p.add_argument("--quick", action="store_true", help="two run lengths, no EDMD bias studies")
    p.add_argument("--only", choices=["precision", "bias", "perturbations", "render"],
                   help="one part (the other keeps its numbers from raw.json), or render the document from raw.json")
    p.add_argument("--engines", default=",".join(ENGINES), help="comma list of the engines of the precision part")
    p.add_argument("--out", default=os.path.join(ROOT, "docs"))
    args = p.parse_args()
    if args.replicas < 3:
        sys.exit("--replicas: at least 3 for a spread")
    start = time.time()
    work = tempfile.mkdtemp(prefix="granfd-wp-")
    # Each part's numbers are kept in docs/work-precision/raw.json, so that --only redoes one part
    # and the document still holds both.
    raw_path = os.path.join(args.out, "work-precision", "raw.json")
    os.makedirs(os.path.dirname(raw_path), exist_ok=True)
    raw = {}
    if os.path.exists(raw_path):
        with open(raw_path) as f:
            raw = json.load(f)

    def save():
        with open(raw_path, "w") as f:
            json.dump(raw, f, indent=1)

    if args.only != "render":
        raw["version"] = version(args.granfd)
    try:
        runner = Runner(args.granfd, work)
        if args.only in (None, "precision"):
            engines = [e for e in args.engines.split(",") if e]
            for e in engines:
                if e not in ENGINES:
                    sys.exit("--engines: %s is not one of %s" % (e, ", ".join(ENGINES)))
            rows, sig = precision(runner, args.replicas, args.quick, engines)
            # Engines not rerun keep their earlier rows.
            old = raw.get("precision", {})
            kept_rows = {e: r for e, r in old.get("rows", {}).items() if e not in engines}
            kept_sig = [x for x in old.get("global_sigmas", []) if x[0] not in engines]
            seconds = old.get("seconds", {}) if isinstance(old.get("seconds"), dict) else {}
            seconds.update({e: (time.time() - start) / len(engines) for e in engines})
            raw["precision"] = {"rows": {**kept_rows, **rows},
                                "global_sigmas": kept_sig + [[e, l, s, c] for (e, l), (s, c) in sig.items()],
                                "seconds": seconds}
            save()
        if args.only in (None, "bias"):
            t0 = time.time()
            raw["bias"] = {"studies": bias(runner, args.replicas, args.quick), "seconds": time.time() - t0}
            save()
        if args.only in (None, "perturbations"):
            t0 = time.time()
            new = bias_perturbations(runner, args.replicas)
            old = raw.setdefault("bias", {"studies": [], "seconds": 0})
            titles = {s[0] for s in new}
            old["studies"] = [s for s in old["studies"] if s[0] not in titles] + new
            old["seconds"] = old.get("seconds", 0) + time.time() - t0
            save()
    finally:
        shutil.rmtree(work, ignore_errors=True)
    rows = {e: raw["precision"]["rows"][e] for e in ENGINES if e in raw.get("precision", {}).get("rows", {})}
    sig = {(e, l): (s, c) for e, l, s, c in raw.get("precision", {}).get("global_sigmas", [])}
    studies = raw.get("bias", {}).get("studies", [])
    plots(rows, os.path.join(args.out, "work-precision"))
    ps = raw.get("precision", {}).get("seconds", 0)
    seconds = (sum(ps.values()) if isinstance(ps, dict) else ps) + raw.get("bias", {}).get("seconds", 0)
    args.run_version = raw.get("version", "58986d2")  # the runs of 2026-12-16 were made with 58986d2
    write_markdown(os.path.join(args.out, "work-precision.md"), rows, sig, studies, args.replicas, args, seconds)
    print("wrote %s" % os.path.join(args.out, "work-precision.md"))


if __name__ == "__main__":
    main()
