"""granfd's own H5MD layout is versioned (formats/include/granfd/formats/schema.hpp): a file states
schema_version 3 and its run parameters as named attributes; a schema-2 file (no version, the
seven numbers as the positional physics/scalars) and a schema-1 file (markers under
/observables) analyse to the same JSON; a newer version than this granfd reads is refused in one
line naming it, exit 3. Files rewritten with h5py. Usage: schema_versions.py GRANFD WORKDIR"""
import json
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
    missing("schema_versions", f"h5py or numpy cannot be imported ({error})", "python3-h5py")

granfd, work = sys.argv[1], sys.argv[2]
shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)
failures = []


def analysis(path):
    done = subprocess.run([granfd, "analyze", path, "--json", "-"], capture_output=True, text=True)
    if done.returncode != 0:
        failures.append(f"{path}: exit {done.returncode}: {done.stderr.strip()}")
        return None
    doc = json.loads(done.stdout.replace(os.path.basename(path), "FILE"))  # notes name the file
    doc.pop("files"), doc.pop("granfd_version")
    return doc


scene = os.path.join(work, "scene.toml")
with open(scene, "w") as f:  # kicks: markers to move between the layouts
    f.write(small_scene(measurements='"temperature", "msd", "response"') +
            "[perturbation.kick]\namplitude = 0.05\nmode = 1\ninterval = 5.0\n")
new = os.path.join(work, "v3.h5")
subprocess.run([granfd, "simulate", scene, "-o", new], check=True, capture_output=True)
with h5py.File(new, "r") as f:
    params, physics = f["/parameters/granfd"], f["/parameters/granfd/physics"]
    if int(params.attrs["schema_version"]) != 3:
        failures.append(f"schema_version {params.attrs['schema_version']}, expected 3")
    for name in ("dimension", "number_density", "packing_fraction", "xi0_squared", "zeta", "bath_temperature",
                 "bath_gamma"):
        if name not in physics.attrs:
            failures.append(f"physics lacks the attribute {name}")
    if "scalars" in physics:
        failures.append("physics still holds the positional scalars")
reference = analysis(new)
if reference is not None and not any("Gaussian" in n for n in reference["notes"]):
    failures.append("the run parameters did not reach the kinetic theory: " + "; ".join(reference["notes"]))

# Schema 2: no version, the seven numbers positional.
v2 = os.path.join(work, "v2.h5")
shutil.copy(new, v2)
with h5py.File(v2, "r+") as f:
    physics = f["/parameters/granfd/physics"]
    names = ("dimension", "number_density", "packing_fraction", "xi0_squared", "zeta", "bath_temperature", "bath_gamma")
    physics.create_dataset("scalars", data=np.array([float(physics.attrs[n]) for n in names]))
    for n in names:
        del physics.attrs[n]
    del f["/parameters/granfd"].attrs["schema_version"]
if analysis(v2) != reference:
    failures.append("a schema-2 file analyses differently")

# Schema 1: no version, markers under /observables.
v1 = os.path.join(work, "v1.h5")
shutil.copy(v2, v1)
with h5py.File(v1, "r+") as f:
    f.move("/parameters/granfd/perturbation", "/observables/perturbation")
if analysis(v1) != reference:
    failures.append("a schema-1 file analyses differently")

# A version from the future.
v9 = os.path.join(work, "v9.h5")
shutil.copy(new, v9)
with h5py.File(v9, "r+") as f:
    f["/parameters/granfd"].attrs["schema_version"] = np.int32(9)
done = subprocess.run([granfd, "analyze", v9], capture_output=True, text=True)
last = done.stderr.strip().splitlines()[-1] if done.stderr.strip() else ""
if done.returncode != 3 or "schema_version 9 is newer than this granfd reads (3)" not in last:
    failures.append(f"schema 9: exit {done.returncode}: {last}")

for failure in failures:
    print("FAIL", failure)
print("schema 3 written, 2 and 1 read alike, 9 refused" if not failures else f"{len(failures)} failures")
sys.exit(1 if failures else 0)
