#!/usr/bin/env python3
"""A real LAMMPS run with a drag (examples/lammps-drag) gets the mobility and the Einstein check
through its protocol, each number within 3 standard errors of its exact value.

Usage: lammps_run_with_a_protocol.py GRANFD_BINARY EXAMPLE_DIR WORK_DIR

LAMMPS (Debian's lammps, `lmp`) runs in.drag: Ornstein–Uhlenbeck particles (fix langevin,
damp = 2), ±F by fix addforce on ids 1…200 during five segments, a dump with ITEM: TIME lines
before each TIMESTEP (LAMMPS' order). granfd analyze with protocol.toml must give μ = damp/m = 2,
D = Tμ = 2, T = 1 and T_Einstein/T = 1. Exits 77 (skipped) when LAMMPS is missing, unless
GRANFD_REQUIRE_PYTHON_TOOLS=1 (scripts/test sets it, so CI cannot skip it).
"""
import json
import os
import shutil
import subprocess
import sys

from missing_tool import missing


def main():
    granfd, example, work = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2]), sys.argv[3]
    lmp = shutil.which("lmp") or shutil.which("lmp_serial")
    if lmp is None:
        missing("lammps_run_with_a_protocol", "LAMMPS (lmp) is not installed", "lammps")
    os.makedirs(work, exist_ok=True)
    r = subprocess.run([lmp, "-in", os.path.join(example, "in.drag"), "-log", "none", "-screen", "none"], cwd=work,
                       capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit(f"lmp: exit {r.returncode}: {r.stdout[-400:]}{r.stderr[-400:]}")
    dump = os.path.join(work, "drag.lammpstrj")
    out = os.path.join(work, "drag.json")
    r = subprocess.run([granfd, "analyze", dump, "--overwrite", "--protocol", os.path.join(example, "protocol.toml"), "--max-lag", "25",
                        "--blocks", "4", "--json", out], capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit(f"granfd analyze: exit {r.returncode}: {r.stderr.strip()}")
    with open(out) as f:
        result = json.load(f)
    species = result["species"][0]
    exact = {"temperature": 1.0, "diffusion": 2.0, "mobility": 2.0, "einstein_ratio": 1.0}
    failures = []
    for key, value in exact.items():
        e = species[key]
        if e is None:
            failures.append(f"{key} is missing")
            continue
        if "warning" in e:
            failures.append(f"{key} is flagged: {e['warning']}")
        if abs(e["value"] - value) > 3 * e["error"]:
            failures.append(f"{key} = {e['value']} ± {e['error']}, exact {value}: more than 3 standard errors apart")
    info = json.loads(subprocess.run([granfd, "info", dump, "--json"], capture_output=True, text=True, check=True).stdout)
    if info["time"] is None or abs(info["time"]["last"] - 270.0) > 1e-9:
        failures.append(f"the dump's ITEM: TIME lines are not read: time {info['time']}")
    for line in failures:
        print("FAIL", line)
    if failures:
        sys.exit(1)
    print("lammps protocol ok: " + ", ".join(f"{k} {species[k]['value']:.4f} ± {species[k]['error']:.4f}" for k in exact))


if __name__ == "__main__":
    main()
