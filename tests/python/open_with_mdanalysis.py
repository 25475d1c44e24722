#!/usr/bin/env python3
"""A granfd trajectory opens in the readers users already run: MDAnalysis' H5MD reader and h5py.

Usage: open_with_mdanalysis.py GRANFD_BINARY WORK_DIR

Simulates a 3-D DSMC run with a drag (so that the perturbation markers are written), then checks
that MDAnalysis (Debian's python3-mdanalysis) reads every frame with the positions, velocities,
times and box that h5py reads from the datasets, and that h5py finds the unit attributes. Exits 77 (skipped) when MDAnalysis or h5py is missing, unless
GRANFD_REQUIRE_PYTHON_TOOLS=1 (scripts/test sets it, so CI cannot skip it).
"""
import os
import subprocess
import sys
import warnings

from missing_tool import missing

try:
    import h5py
    import MDAnalysis as mda
    import numpy as np
except ImportError as e:
    missing("open_with_mdanalysis", e, "python3-mdanalysis and python3-h5py")

SCENE = """
method = "dsmc-cells"
dimension = 3
seed = 7
measurements = ["temperature", "msd", "mobility"]
[box]
number_density = 0.05
[[species]]
name = "A"
count = 60
mass = 1.0
[[species]]
name = "B"
count = 40
mass = 3.0
[restitution]
AA = 0.3
AB = 0.5
BB = 0.7
[thermostat]
kind = "white-noise"
xi0_squared = 0.01
zeta = 0.0
[time]
dt = 0.05
equilibration = 5.0
production = 12.0
[output]
interval = 0.5
[perturbation.drag]
amplitude = 0.01
tagged = [0, 1]
segment = 4.0
"""


def read_stored(path):
    """Frames as the file stores them, through h5py: (box diagonal, time, positions, velocities)."""
    with h5py.File(path, "r") as f:
        g = f["/particles/all"]
        edges = g["box/edges/value"][()]
        times = g["position/time"][()]
        pos, vel = g["position/value"][()], g["velocity/value"][()]
    return [(list(np.diag(edges[t])), times[t], pos[t], vel[t]) for t in range(len(times))]


def main():
    granfd, work = sys.argv[1], sys.argv[2]
    os.makedirs(work, exist_ok=True)
    scene = os.path.join(work, "scene3d.toml")
    run = os.path.join(work, "run3d.h5")
    with open(scene, "w") as f:
        f.write(SCENE)
    subprocess.run([granfd, "simulate", scene, "-o", run, "-q", "--overwrite"], check=True, stdout=subprocess.DEVNULL)
    reference = read_stored(run)

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        # Reduced units are no unit MDAnalysis knows: convert_units=False is its documented way to
        # read them. No other argument, no preprocessing of the file.
        u = mda.Universe.empty(100, trajectory=True)
        u.load_new(run, format="H5MD", convert_units=False)
    failures = []
    if u.trajectory.n_frames != len(reference):
        failures.append(f"MDAnalysis reads {u.trajectory.n_frames} frames, the export holds {len(reference)}")
    for ts in u.trajectory:
        diag, time, pos, vel = reference[ts.frame]
        if not np.allclose(ts.dimensions, diag + [90.0, 90.0, 90.0]):
            failures.append(f"frame {ts.frame}: box {ts.dimensions}, expected {diag} and right angles")
        if abs(ts.time - time) > 1e-9 * max(1.0, abs(time)):
            failures.append(f"frame {ts.frame}: time {ts.time}, expected {time}")
        # MDAnalysis holds coordinates in float32.
        if not np.allclose(ts.positions, pos, rtol=0, atol=1e-5 * max(diag)):
            failures.append(f"frame {ts.frame}: positions differ by {np.abs(ts.positions - pos).max()}")
        if not np.allclose(ts.velocities, vel, rtol=1e-6, atol=1e-6):
            failures.append(f"frame {ts.frame}: velocities differ by {np.abs(ts.velocities - vel).max()}")
    if "temperature" not in u.trajectory.ts.data:
        failures.append("the observables are not in ts.data")

    with h5py.File(run, "r") as f:
        def unit(name):
            return f[name].attrs["unit"].decode() if "unit" in f[name].attrs else None
        expected = {
            "/observables/temperature/time": "tau",
            "/observables/temperature/value": "m sigma+2 tau-2",
            "/particles/all/mass": "m",
            "/parameters/granfd/perturbation/drag/force": "m sigma tau-2",
        }
        for name, want in expected.items():
            if unit(name) != want:
                failures.append(f"h5py: {name} unit {unit(name)!r}, expected {want!r}")
        if f["/h5md/modules/units"].attrs["system"].decode() != "reduced":
            failures.append("h5py: /h5md/modules/units system is not 'reduced'")
        positions = f["/particles/all/position/value"][()]
        if positions.shape != (len(reference), 100, 3):
            failures.append(f"h5py: position/value has shape {positions.shape}")

    for line in failures:
        print("FAIL", line)
    if failures:
        sys.exit(1)
    print(f"mdanalysis ok: {u.trajectory.n_frames} frames of {u.atoms.n_atoms} particles, box {u.dimensions[:3]}")


if __name__ == "__main__":
    main()
