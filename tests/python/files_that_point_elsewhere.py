"""A file is read as itself (hostile input, round two, finding 3): an H5MD file whose position data
are an external link (to a FIFO: reading would block), a virtual dataset whose source is missing
(read as zeros: T = 0 ± 0), or external raw storage (bytes of a neighbouring file), and a
partial with a hard-link cycle, are each refused in one line naming the dataset, exit 3, within
seconds. Usage: files_that_point_elsewhere.py GRANFD WORKDIR"""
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
    missing("files_that_point_elsewhere", f"h5py or numpy cannot be imported ({error})", "python3-h5py")

granfd, work = sys.argv[1], sys.argv[2]
shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)
failures = []

scene = os.path.join(work, "scene.toml")
with open(scene, "w") as f:
    f.write(small_scene())
good = os.path.join(work, "good.h5")
subprocess.run([granfd, "simulate", scene, "-o", good], check=True, capture_output=True)
with h5py.File(good, "r") as f:
    group = "/particles/" + list(f["particles"].keys())[0]
    position = f[group + "/position/value"][...]


def run(args, timeout=20):
    try:
        p = subprocess.run([granfd] + args, capture_output=True, text=True, timeout=timeout)
    except subprocess.TimeoutExpired:
        return None
    return p


def expect_refused(name, path, words, commands=("info", "analyze")):
    for command in commands:
        args = [command, path] + (["--json", os.path.join(work, name + ".json")] if command == "analyze" else [])
        p = run(args)
        if p is None:
            failures.append(f"{name}: granfd {command} did not finish within 20 s")
            continue
        lines = [l for l in p.stderr.splitlines() if l.strip()]
        if p.returncode != 3 or not lines or not all(w in lines[-1] for w in words):
            failures.append(f"{name}: granfd {command} exit {p.returncode}, stderr {p.stderr.strip()!r}")


def copy_with(name, replace):
    path = os.path.join(work, name + ".h5")
    shutil.copy(good, path)
    with h5py.File(path, "a") as f:
        del f[group + "/position/value"]
        replace(f, group + "/position/value")
    return path


# 1. An external link to a FIFO: following it would block forever.
fifo = os.path.join(work, "fifo.h5")
os.mkfifo(fifo)
path = copy_with("external_link", lambda f, at: f.__setitem__(at, h5py.ExternalLink(fifo, "/data")))
expect_refused("external_link", path, ["position/value", "external link", "fifo.h5"])

# 2. A virtual dataset whose source file is missing: HDF5 reads the fill value, zeros.
def virtual(f, at):
    layout = h5py.VirtualLayout(shape=position.shape, dtype=position.dtype)
    layout[...] = h5py.VirtualSource(os.path.join(work, "missing.h5"), "/data", shape=position.shape)
    f.create_virtual_dataset(at, layout, fillvalue=0)
path = copy_with("virtual", virtual)
expect_refused("virtual", path, ["position/value", "virtual dataset"])

# 3. External raw storage: the bytes of a neighbouring file.
neighbour = os.path.join(work, "neighbour.bin")
with open(neighbour, "wb") as out:
    out.write(np.random.default_rng(1).random(position.size).astype(position.dtype).tobytes())
def external(f, at):
    f.create_dataset(at, shape=position.shape, dtype=position.dtype,
                     external=[(neighbour, 0, position.nbytes)])
path = copy_with("external_storage", external)
expect_refused("external_storage", path, ["position/value", "external raw"])
p = run(["import", path, "-o", os.path.join(work, "imported.h5")])
if p is None or p.returncode != 3 or os.path.exists(os.path.join(work, "imported.h5")):
    failures.append(f"external_storage: import copied it: {p and (p.returncode, p.stderr.strip())}")

# 4. A partial whose group links back to its parent: refused at once.
partial = os.path.join(work, "run.partial.h5")
p = run(["analyze", good, "--partial", partial])
if p is None or p.returncode != 0:
    failures.append(f"partial: analyze --partial failed: {p and p.stderr.strip()}")
else:
    with h5py.File(partial, "a") as f:
        root = [k for k in f.keys()][0]
        sub = [k for k, v in f[root].items() if isinstance(v, h5py.Group)]
        target = f[root][sub[0]] if sub else f[root]
        target["loop"] = f[root]  # a hard link to an ancestor
    p = run(["merge", partial, "--json", os.path.join(work, "merged.json")])
    if p is None or p.returncode != 3 or "a cycle" not in p.stderr:
        failures.append(f"partial with a cycle: merge {p and (p.returncode, p.stderr.strip())}")

# The untouched file still reads.
p = run(["info", good])
if p is None or p.returncode != 0:
    failures.append(f"good file: info {p and (p.returncode, p.stderr.strip())}")

for failure in failures:
    print(failure)
print("every file that points elsewhere refused" if not failures else f"{len(failures)} failures")
sys.exit(1 if failures else 0)
