"""Partials are validated like trajectories (hostile input, round two, finding 8): a partial whose
"files" lies (1e30 silently dropped files; 1 for two), whose times are NaN or decreasing, whose
n_particles is 1e300, whose mobility option is 99 or whose curve holds an infinity is refused by
merge in one line naming the partial and the key, exit 3 (a product's NaN is granfd's own "no
value", as a single tracer's empty origin blocks have: it is read as such). A partial of a single
tracer, with such NaNs, still merges. Usage: damaged_partials.py GRANFD WORKDIR"""
import os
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
    missing("damaged_partials", f"h5py or numpy cannot be imported ({error})", "python3-h5py")

granfd, work = sys.argv[1], sys.argv[2]
shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)
scene = os.path.join(work, "scene.toml")
with open(scene, "w") as f:
    f.write(small_scene(2, '"temperature", "msd", "zero-field-mobility"'))
run = os.path.join(work, "run.h5")
subprocess.run([granfd, "simulate", scene, "-o", run, "-q"], check=True, capture_output=True)
partial = os.path.join(work, "good.partial.h5")
subprocess.run([granfd, "analyze", os.path.join(work, "run.r0000.h5"), os.path.join(work, "run.r0001.h5"),
                "--partial", partial], check=True, capture_output=True)
failures = []


def merge(path):
    return subprocess.run([granfd, "merge", path, "--json", "-"], capture_output=True, text=True, timeout=60)


p = merge(partial)
if p.returncode != 0:
    failures.append(f"the undamaged partial: merge exit {p.returncode}: {p.stderr.strip()}")

root = "granfd_partial"
with h5py.File(partial, "r") as f:
    first_file = sorted(f[root + "/file"].keys())[0]
    curve = None
    def find(name, obj):
        global curve
        if curve is None and isinstance(obj, h5py.Dataset) and obj.dtype.kind == "f" and obj.size > 8 \
                and name.startswith(f"file/{first_file}/") and "/info/" not in name:
            curve = name
    f[root].visititems(find)


def damaged(name, key, change):
    path = os.path.join(work, name + ".partial.h5")
    shutil.copy(partial, path)
    with h5py.File(path, "a") as f:
        data = f[root + "/" + key][...]
        del f[root + "/" + key]
        f[root + "/" + key] = change(np.array(data, dtype=float))
    return path


cases = [
    ("files_huge", "files", lambda a: a * 0 + 1e30, "files"),
    ("files_short", "files", lambda a: a * 0 + 1, "files = 1, but it holds 2"),
    ("time_nan", f"file/{first_file}/info/time", lambda a: np.where(np.arange(a.size) == 3, np.nan, a), "info/time"),
    ("time_back", f"file/{first_file}/info/time", lambda a: a[::-1].copy(), "info/time is not increasing"),
    ("particles_huge", f"file/{first_file}/info/n_particles", lambda a: a * 0 + 1e300, "info/n_particles"),
    ("mobility_99", "options/mobility", lambda a: a * 0 + 99, "options/mobility"),
    ("curve_inf", curve, lambda a: np.where(np.arange(a.size) == 5, np.inf, a), curve),
]
for name, key, change, words in cases:
    p = merge(damaged(name, key, change))
    lines = [l for l in p.stderr.splitlines() if l.strip()]
    if p.returncode != 3 or len(lines) != 1 or words not in lines[0] or name not in lines[0]:
        failures.append(f"{name} ({key}): merge exit {p.returncode}, stderr {p.stderr.strip()!r}")

# A run that writes one tracer only ([output] particles): the gas' MSD products are NaN, "no value".
tracer_scene = os.path.join(work, "tracer.toml")
with open(scene) as f:
    text = f.read()
text = text.replace('[restitution]\nAA = 0.9', '[[species]]\nname = "T"\ncount = 1\nmass = 1.0\n[restitution]\nall = 0.9')
text = text.replace('measurements = ["temperature", "msd", "zero-field-mobility"]', 'measurements = ["temperature", "msd"]')
text = text.replace('interval = 0.5', 'interval = 0.5\nparticles = ["T"]')
with open(tracer_scene, "w") as f:
    f.write(text)
subprocess.run([granfd, "simulate", tracer_scene, "-o", os.path.join(work, "t.h5"), "-q"], check=True,
               capture_output=True)
for r in ("0000", "0001"):
    subprocess.run([granfd, "analyze", os.path.join(work, f"t.r{r}.h5"), "--partial", os.path.join(work, f"t{r}.h5")],
                   check=True, capture_output=True)
p = subprocess.run([granfd, "merge", os.path.join(work, "t0000.h5"), os.path.join(work, "t0001.h5"), "--json", "-"],
                   capture_output=True, text=True, timeout=60)
if p.returncode != 0:
    failures.append(f"a tracer's partials: merge exit {p.returncode}: {p.stderr.strip()}")

for failure in failures:
    print(failure)
print("every damaged partial refused" if not failures else f"{len(failures)} failures")
sys.exit(1 if failures else 0)
