"""Sizes that lie are checked before anything is allocated (hostile input, round two, finding 4): a
deflated dataset claiming 10¹² frames, a LAMMPS header claiming 10⁷ atoms over blank lines, a
scene of 20 species × 10⁸ particles, and a budget set with --max-memory: each refused in one line
naming the dataset, line or key and the size (exit 3, or 2 for the scene), with little memory
used. Usage: sizes_that_lie.py GRANFD WORKDIR"""
import os
import resource
import shutil
import subprocess
import sys

sys.path.insert(0, os.path.dirname(__file__))
from missing_tool import missing  # noqa: E402
from small_scene import small_scene  # noqa: E402

try:
    import h5py
    import numpy as np
except ImportError as error:
    missing("sizes_that_lie", f"h5py or numpy cannot be imported ({error})", "python3-h5py")

granfd, work = sys.argv[1], sys.argv[2]
shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)
failures = []


def refused(name, args, code, words, max_rss_mb=200):
    before = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
    p = subprocess.run([granfd] + args, capture_output=True, text=True, timeout=60)
    rss = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss / 1024  # KiB → MiB, the largest child so far
    lines = [line for line in p.stderr.splitlines() if line.strip()]
    if p.returncode != code or len(lines) != 1 or not all(w in lines[0] for w in words):
        failures.append(f"{name}: exit {p.returncode}, stderr {p.stderr.strip()!r}")
    if rss > max_rss_mb and rss * 1024 > before:
        failures.append(f"{name}: {rss:.0f} MiB resident before refusing")


scene = os.path.join(work, "scene.toml")
with open(scene, "w") as f:
    f.write(small_scene())
good = os.path.join(work, "good.h5")
subprocess.run([granfd, "simulate", scene, "-o", good, "-q"], check=True, capture_output=True)

# 1. A deflated dataset claiming 10¹² frames in a few kilobytes.
lying = os.path.join(work, "lying.h5")
shutil.copy(good, lying)
with h5py.File(lying, "a") as f:
    group = "/particles/" + list(f["particles"].keys())[0] + "/position"
    del f[group + "/step"]
    d = f.create_dataset(group + "/step", shape=(10**12,), dtype="i8", chunks=(4096,), compression="gzip")
    d[:4096] = np.arange(4096)
refused("deflated 1e12 frames", ["info", lying], 3, ["position/step", "over the memory budget"])

# 2. A LAMMPS header claiming 10⁷ atoms, the atom lines blank.
dump = os.path.join(work, "blank.lammpstrj")
with open(dump, "w") as f:
    f.write("ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n10000000\nITEM: BOX BOUNDS pp pp pp\n0 10\n0 10\n-0.5 0.5\n"
            "ITEM: ATOMS id type x y z\n" + "\n" * 10000000)
refused("blank atom lines", ["info", dump, "--dt", "0.01"], 3, ["blank.lammpstrj:", "0 columns"], max_rss_mb=100)

# 3. 20 species × 10⁸ particles: refused by --check, not "out of memory" later.
big = small_scene().replace('[[species]]\nname = "A"\ncount = 40\nmass = 1.0\n',
                            "".join(f'[[species]]\nname = "S{k}"\ncount = 100000000\nmass = 1.0\n' for k in range(20)))
big = big.replace("[restitution]\nAA = 0.9", "[restitution]\nall = 0.9")
big_scene = os.path.join(work, "big.toml")
with open(big_scene, "w") as f:
    f.write(big)
refused("20 x 1e8 particles", ["simulate", "--check", big_scene], 2, ["2e+09 particles", "over the memory budget"])

# 4. The budget is the user's: --max-memory 1K refuses even the small run's datasets, naming one.
refused("--max-memory 1K", ["--max-memory", "1K", "analyze", good], 3, ["over the memory budget of 1000 bytes"])
refused("--max-memory nonsense", ["--max-memory", "lots", "info", good], 2, ["--max-memory 'lots' is not a positive byte count"])

for failure in failures:
    print(failure)
print("every lying size refused" if not failures else f"{len(failures)} failures")
sys.exit(1 if failures else 0)
