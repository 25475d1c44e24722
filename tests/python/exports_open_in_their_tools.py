#!/usr/bin/env python3
"""granfd's exports of a 2-D run open in the tools they are for, frame by frame, and a 2-D run
stored in a 3-D file is analysed in 2-D.

Usage: exports_open_in_their_tools.py GRANFD_BINARY WORK_DIR

A small 2-D DSMC mixture is simulated; the reference is what h5py reads from its datasets. Then:
  export --to h5md3   MDAnalysis' H5MD reader: every frame's positions (z = 0), velocities, time, box
  export --to lammps  MDAnalysis' LAMMPSDUMP reader: the same (its positions shifted by the box's
                      lower bounds, as it reads every dump) and types; and LAMMPS' own read_dump
                      (Debian's lammps) of the last frame
  export --to extxyz  ASE's reader: positions, get_velocities(), get_masses(), cell, pbc, time,
                      symbols (X for names that are not elements) and granfd's names in `type`
and a 3-D copy of the run without granfd's padding mark (as MDAnalysis or another writer would
store a 2-D run) gives the same T_s and D_s as the 2-D file, with a warning that names the flat
axis. Exits 77 (skipped) when MDAnalysis, ASE or h5py is missing, unless
GRANFD_REQUIRE_PYTHON_TOOLS=1 (scripts/test sets it, so CI cannot skip it).
"""
import json
import os
import shutil
import subprocess
import sys
import warnings

from missing_tool import missing

try:
    import ase.io
    import h5py
    import MDAnalysis as mda
    import numpy as np
except ImportError as e:
    missing("exports_open_in_their_tools", e, "python3-mdanalysis, python3-ase and python3-h5py")

SCENE = """
method = "dsmc-homogeneous"
dimension = 2
seed = 11
measurements = ["temperature", "msd"]
[box]
number_density = 0.1
[[species]]
name = "A"
count = 60
mass = 1.0
[[species]]
name = "Ar"
count = 40
mass = 3.0
[restitution]
AA = 0.3
AAr = 0.5
ArAr = 0.7
[thermostat]
kind = "white-noise"
xi0_squared = 0.01
zeta = 0.0
[time]
dt = 0.05
equilibration = 20.0
production = 100.0
[output]
interval = 0.5
"""

failures = []


def check(ok, message):
    if not ok:
        failures.append(message)


def read_stored(path):
    """Box diagonal, times, positions [T][N][d], velocities, species index and mass per particle."""
    with h5py.File(path, "r") as f:
        g = f["/particles/all"]
        edges = np.diag(g["box/edges/value"][0])
        return (edges, g["position/time"][()], g["position/value"][()], g["velocity/value"][()],
                g["species"][()], g["mass"][()])


def padded(a):
    """[..., 2] → [..., 3] with z = 0."""
    return np.concatenate([a, np.zeros(a.shape[:-1] + (1,))], axis=-1)


def run(granfd, *args):
    r = subprocess.run([granfd, *args], capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit(f"granfd {' '.join(args)}: exit {r.returncode}: {r.stderr.strip()}")
    return r


def check_mdanalysis_h5md(path, ref):
    edges, times, pos, vel, _, _ = ref
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        u = mda.Universe.empty(pos.shape[1], trajectory=True)
        u.load_new(path, format="H5MD", convert_units=False)
    check(u.trajectory.n_frames == len(times), f"h5md3: MDAnalysis reads {u.trajectory.n_frames} frames")
    for ts in u.trajectory:
        t = ts.frame
        check(np.allclose(ts.dimensions, list(edges) + [1.0, 90, 90, 90]), f"h5md3 frame {t}: box {ts.dimensions}")
        check(abs(ts.time - times[t]) <= 1e-9 * max(1, times[t]), f"h5md3 frame {t}: time {ts.time}")
        # MDAnalysis holds coordinates in float32.
        check(np.allclose(ts.positions, padded(pos[t]), rtol=0, atol=1e-5 * edges.max()), f"h5md3 frame {t}: positions")
        check(np.allclose(ts.velocities, padded(vel[t]), rtol=1e-6, atol=1e-6), f"h5md3 frame {t}: velocities")
    return u.trajectory.n_frames


def check_mdanalysis_dump(path, ref):
    edges, times, pos, vel, species, mass = ref
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        u = mda.Universe(path, format="LAMMPSDUMP", topology_format="LAMMPSDUMP", dt=times[1] - times[0])
    check(u.trajectory.n_frames == len(times), f"lammps: MDAnalysis reads {u.trajectory.n_frames} frames")
    check(list(u.atoms.types) == [str(s + 1) for s in species], "lammps: types are not species index + 1")
    # MDAnalysis moves every dump's box to the origin: positions less the lower bounds (z: −0.5).
    shift = np.array([0.0, 0.0, 0.5])
    for ts in u.trajectory:
        t = ts.frame
        check(np.allclose(ts.dimensions, list(edges) + [1.0, 90, 90, 90]), f"lammps frame {t}: box {ts.dimensions}")
        check(abs(ts.time - times[t]) <= 1e-9 * max(1, times[t]), f"lammps frame {t}: time {ts.time}")
        check(np.allclose(ts.positions, padded(pos[t]) + shift, rtol=0, atol=1e-5 * edges.max()),
              f"lammps frame {t}: positions")
        check(np.allclose(ts.velocities, padded(vel[t]), rtol=1e-6, atol=1e-6), f"lammps frame {t}: velocities")
    return u.trajectory.n_frames


def check_lammps_read_dump(path, ref, work):
    """LAMMPS reads the last frame with read_dump and writes it as a data file."""
    lmp = shutil.which("lmp") or shutil.which("lmp_serial")
    if lmp is None:
        if os.environ.get("GRANFD_REQUIRE_PYTHON_TOOLS") == "1":
            failures.append("LAMMPS (Debian's lammps, lmp) is not installed")
        return "LAMMPS not installed: read_dump not tried"
    edges, times, pos, vel, species, mass = ref
    step = int(round(times[-1] / 0.05))
    script = os.path.join(work, "in.read_dump")
    data = os.path.join(work, "read_dump.data")
    with open(script, "w") as f:
        f.write(f"""units lj
dimension 2
atom_style atomic
boundary p p p
region box block 0 {edges[0]!r} 0 {edges[1]!r} -0.5 0.5
create_box 2 box
mass 1 {mass[species == 0][0]!r}
mass 2 {mass[species == 1][0]!r}
read_dump {path} {step} x y vx vy ix iy box yes add yes
write_data {data}
""")
    r = subprocess.run([lmp, "-in", script, "-log", "none", "-screen", "none"], capture_output=True, text=True)
    if r.returncode != 0:
        failures.append(f"LAMMPS read_dump: exit {r.returncode}: {r.stdout[-300:]} {r.stderr[-300:]}")
        return "failed"
    atoms = {}
    with open(data) as f:
        lines = f.read().split("\n")
    start = lines.index(next(l for l in lines if l.startswith("Atoms"))) + 2
    for line in lines[start:]:
        if not line.strip():
            break
        w = line.split()
        atoms[int(w[0])] = (float(w[2]), float(w[3]), int(w[5]), int(w[6]))
    for i in range(pos.shape[1]):
        x, y, ix, iy = atoms[i + 1]
        check(abs(x - pos[-1][i][0]) < 1e-9 and abs(y - pos[-1][i][1]) < 1e-9, f"LAMMPS read_dump: atom {i + 1} at {x, y}")
    return f"LAMMPS read_dump: {len(atoms)} atoms of the last frame"


def check_ase(path, ref):
    edges, times, pos, vel, species, mass = ref
    frames = ase.io.read(path, index=":")
    check(len(frames) == len(times), f"extxyz: ASE reads {len(frames)} frames")
    names = ["A", "Ar"]
    for t, atoms in enumerate(frames):
        check(np.allclose(atoms.cell.lengths(), list(edges) + [1.0]), f"extxyz frame {t}: cell {atoms.cell}")
        check(list(atoms.pbc) == [True, True, False], f"extxyz frame {t}: pbc {atoms.pbc}")
        check(abs(atoms.info["Time"] - times[t]) <= 1e-12 * max(1, times[t]), f"extxyz frame {t}: Time")
        check(np.array_equal(atoms.positions, padded(pos[t])), f"extxyz frame {t}: positions")
        check(np.allclose(atoms.get_velocities(), padded(vel[t]), rtol=1e-14, atol=1e-15), f"extxyz frame {t}: velocities")
        check(np.array_equal(atoms.get_masses(), mass), f"extxyz frame {t}: masses")
        symbols = atoms.get_chemical_symbols()
        check(symbols == [["X", "Ar"][s] for s in species], f"extxyz frame {t}: symbols {symbols[:3]}")
        check(list(atoms.arrays["type"]) == [names[s] for s in species], f"extxyz frame {t}: type column")
    return len(frames)


def fd_numbers(granfd, path, work, name):
    out = os.path.join(work, name + ".json")
    r = run(granfd, "analyze", path, "--observables", "temperature,msd", "--json", out, "--overwrite")
    with open(out) as f:
        return json.load(f), r.stderr


def check_flat_axis(granfd, run_path, padded_path, work):
    """A 3-D copy whose z is flat, without granfd's padding mark, is analysed in 2-D, with a warning."""
    foreign = os.path.join(work, "flat_z.h5")
    shutil.copy(padded_path, foreign)
    with h5py.File(foreign, "r+") as f:
        del f["/parameters/granfd"].attrs["system_dimension"]
        f["/h5md/creator"].attrs["name"] = np.bytes_("another program")
    original, _ = fd_numbers(granfd, run_path, work, "flat_original")
    flat, stderr = fd_numbers(granfd, foreign, work, "flat_copy")
    check("axis z is flat" in stderr, f"flat z: no warning on stderr ({stderr.strip()[:200]})")
    check(any("axis z is flat" in n for n in flat.get("notes", [])) or "axis z is flat" in json.dumps(flat),
          "flat z: the warning is not in the JSON")
    for a, b in zip(original["species"], flat["species"]):
        for key in ("temperature", "diffusion"):
            x, y = a[key]["value"], b[key]["value"]
            check(abs(x - y) <= 1e-12 * abs(x), f"flat z: {key} of {a['name']} is {y}, the 2-D file's {x}")
    info = json.loads(run(granfd, "info", foreign, "--json").stdout)
    check(info["dimension"] == 2 and info["stored_dimension"] == 3, f"flat z: info says d = {info['dimension']}")
    # --dimension 3 keeps z (then T_s counts three axes, one of them still).
    kept = subprocess.run([granfd, "info", foreign, "--json", "--dimension", "3"], capture_output=True, text=True)
    check(kept.returncode == 0 and json.loads(kept.stdout)["dimension"] == 3, "flat z: --dimension 3 does not keep z")
    # A z that moves in a frame the open did not look at is refused when that frame is read.
    with h5py.File(foreign, "r+") as f:
        z = f["/particles/all/position/value"]
        frames = z.shape[0]
        z[frames // 4 + 1, 7, 2] = 0.25
    moved = subprocess.run([granfd, "analyze", foreign, "--observables", "msd"], capture_output=True, text=True)
    check(moved.returncode == 3 and f"moves at frame {frames // 4 + 1} (particle 7)" in moved.stderr,
          f"a moving z: exit {moved.returncode}, {moved.stderr.strip()[-300:]}")


def main():
    granfd, work = sys.argv[1], sys.argv[2]
    os.makedirs(work, exist_ok=True)
    scene = os.path.join(work, "scene2d.toml")
    with open(scene, "w") as f:
        f.write(SCENE)
    run_path = os.path.join(work, "run2d.h5")
    run(granfd, "simulate", scene, "-o", run_path, "-q", "--overwrite")
    ref = read_stored(run_path)
    outputs = {to: os.path.join(work, "run2d." + ext) for to, ext in
               (("h5md3", "3d.h5"), ("lammps", "lammpstrj"), ("extxyz", "extxyz"))}
    for to, path in outputs.items():
        run(granfd, "export", run_path, "-o", path, "--to", to, "--overwrite")
    n = check_mdanalysis_h5md(outputs["h5md3"], ref)
    check_mdanalysis_dump(outputs["lammps"], ref)
    lammps = check_lammps_read_dump(outputs["lammps"], ref, work)
    check_ase(outputs["extxyz"], ref)
    check_flat_axis(granfd, run_path, outputs["h5md3"], work)
    for line in failures[:40]:
        print("FAIL", line)
    if failures:
        sys.exit(1)
    print(f"exports ok: {n} frames each in MDAnalysis (H5MD, LAMMPSDUMP) and ASE (extxyz); {lammps}; "
          "a flat z analysed in 2-D")


if __name__ == "__main__":
    main()
