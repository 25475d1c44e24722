"""granfd in Python: trajectories as numpy arrays, the analyses of `granfd analyze` as functions
whose results equal the command line's JSON, and runs of scenes.

    import granfd
    granfd.simulate("examples/quickstart/scene.toml", "run.h5")
    r = granfd.analyze("run.h5")
    r.species["A"]["einstein_ratio"]        # {"value": …, "error": …, "samples": …}
    r.series["msd_A"]["value"]              # numpy array
    [c["text"] for c in r.checks]           # the verdicts in words
    t = granfd.open("run.h5"); t.read(0, 10)["position"].shape   # (10, N, d)

Every analysis of the registry is also a function of its own (granfd.msd, granfd.vacf, …).
Errors are exceptions of granfd.Error's kinds, with the command line's one-line messages:
InputError (bad usage or parameter, exit 2), FormatError (a bad file, 3), RunError (a failed run, 4).
The computations run in C++ with the GIL released. Units and conventions: docs/python.md.
"""
import builtins
import json
import os
import tempfile

import numpy as np

from . import _granfd

__version__ = _granfd.version
__all__ = ["Error", "InputError", "FormatError", "RunError", "Result", "Trajectory", "open", "from_arrays",
           "from_universe", "info", "analyze",
           "fdr", "merge", "simulate", "measure", "analyses"]


class Error(Exception):
    """A granfd error: the message names the file, key or option and the value received."""
    exit_code = 1


class InputError(Error, ValueError):
    """Bad usage or parameter (the command line's exit 2)."""
    exit_code = 2


class FormatError(Error):
    """A bad or unsupported file (exit 3)."""
    exit_code = 3


class RunError(Error):
    """A failed run or write (exit 4)."""
    exit_code = 4


_KINDS = {2: InputError, 3: FormatError, 4: RunError}


def _raise(code, message):
    raise _KINDS.get(code, Error)(message)


def _call(fn, *args, **kwargs):
    try:
        return fn(*args, **kwargs)
    except _granfd.NativeError as e:
        message, code = (e.args[0], e.args[1]) if len(e.args) == 2 else (str(e), 4)
        _raise(code, message)


def _run(args, progress=False):
    code, out, message = _granfd.run([str(a) for a in args], progress)
    if code != 0:
        _raise(code, message)
    return out


def analyses():
    """The registry of analyses: [(name, summary, run by default)]."""
    return _granfd.analyses()


# Keyword arguments → the command line's options (the same checks, the same messages).
_FLAGS = {"direct", "plain_response", "wide"}


def _options(kwargs):
    args = []
    for key, value in kwargs.items():
        if value is None or value is False:
            continue
        option = "--" + key.replace("_", "-")
        if key in _FLAGS or value is True:
            args.append(option)
        elif key in ("window", "fit"):
            a, b = value
            args += [option, f"{'' if a is None else a}:{'' if b is None else b}"]
        elif key == "observables":
            args += [option, value if isinstance(value, str) else ",".join(value)]
        elif key == "mass":
            for label, m in dict(value).items():
                args += ["--mass", f"{label}={m}"]
        else:
            args += [option, str(value)]
    return args


class Result:
    """What `granfd analyze --json` writes, with the curves as numpy arrays.

    species: {name: {quantity: {"value", "error", "samples"[, "warning"]} or None}}
    global_: {quantity: estimate}; series: {name: {"lag_time", "value", "error", "count"}} (arrays);
    fits, checks (each with "text", the verdict in words), notes; to_dict()/to_json() give the
    command line's JSON document."""

    def __init__(self, document):
        self._document = document
        self.species = {s["name"]: s for s in document["species"]}
        self.global_ = document["global"]
        self.series = {name: {k: np.asarray([np.nan if x is None else x for x in v], dtype=float)
                              for k, v in curve.items()}
                       for name, curve in document["series"].items()}
        self.fits = document["fits"]
        self.checks = document["checks"]
        self.notes = document["notes"]

    def to_dict(self):
        return json.loads(json.dumps(self._document))

    def to_json(self, indent=2):
        return json.dumps(self._document, indent=indent)

    def warnings(self):
        """Every flagged number, "name: why"."""
        out = []
        for s in self._document["species"]:
            for q, e in s.items():
                if isinstance(e, dict) and "warning" in e:
                    out.append(f"{q}_{s['name']}: {e['warning']}")
        return out

    def __repr__(self):
        return "granfd.Result(" + ", ".join(c["text"] for c in self.checks) + ")"


def _paths(paths):
    out = []
    for p in paths:
        out += [os.fspath(x) for x in p] if isinstance(p, (list, tuple)) else [os.fspath(p)]
    if not out:
        raise InputError("analyze: give one trajectory or more")
    return out


def _json_of(command, paths, options):
    with tempfile.TemporaryDirectory(prefix="granfd-") as tmp:
        out = os.path.join(tmp, "result.json")
        _run([command] + _paths(paths) + _options(options) + ["--json", out])
        with builtins.open(out) as f:
            return json.load(f)


def analyze(*paths, **options):
    """The analysis of one trajectory or an ensemble of realizations (several paths), as
    `granfd analyze PATHS…`: options are its flags without the dashes (observables=["msd"],
    window=(100, None), max_lag=25, fit=(10, 40), blocks=8, mobility="zero-field", direct=True,
    dt=0.01, dimension=2, protocol="p.toml", threads=2, …)."""
    return Result(_json_of("analyze", paths, options))


def fdr(*paths, **options):
    """The FD checks alone (`granfd fdr`); the same Result as analyze."""
    return Result(_json_of("fdr", paths, options))


def merge(*partials, **options):
    """The analysis of an ensemble from partial analyses (`granfd merge`)."""
    return Result(_json_of("merge", partials, options))


def _analysis_function(name, summary):
    def analysis(*paths, **options):
        return Result(_json_of(name, paths, options))
    analysis.__name__ = name
    analysis.__doc__ = f"{summary[0].upper() + summary[1:]} (`granfd {name}`); options as analyze's."
    return analysis


for _name, _summary, _default in _granfd.analyses():
    globals()[_name] = _analysis_function(_name, _summary)
    __all__.append(_name)


def info(path, dt=None, dimension=None):
    """What a trajectory holds: n_particles, n_frames, dimension, species, mass, box, time, fields."""
    return _call(_granfd.info, os.fspath(path), dt, dimension)


class Trajectory:
    """A trajectory of any format granfd reads, read lazily: info, and frames as numpy arrays.
    A Trajectory is a path to every analysis: granfd.analyze(t), granfd.msd(t), … (os.fspath(t))."""

    def __init__(self, path, dt=None, dimension=None):
        self.path = os.fspath(path)
        self._dt, self._dimension = dt, dimension
        self._registered = False
        self.info = info(self.path, dt, dimension)

    @classmethod
    def _of_arrays(cls, name, dimension):
        t = cls.__new__(cls)
        t.path, t._dt, t._dimension, t._registered = name, None, dimension, True
        t.info = info(name, None, dimension)
        return t

    @classmethod
    def from_arrays(cls, positions, *, box=None, time=None, dt=None, step=None, species=None, masses=None,
                    velocities=None, unwrapped=None, dimension=None):
        """A trajectory from numpy arrays, checked as a file is (InputError naming the argument):
        positions T × N × d (or N × d for one frame); box: the d edges of a periodic box (one
        number: a square or cube), None: open; time [T], or dt (time = step · dt), or neither
        (frames numbered, no time: the analyses then ask for one); step [T] (default 0, 1, …);
        species: a label or integer per particle (default: one species); masses: one per
        particle, a {label: mass} dict, or one number; velocities: the shape of positions;
        unwrapped: True, False, or None (judged from the box: positions spanning more than it
        are unwrapped, with a warning). Nothing is written to disk: the arrays are copied."""
        x = np.asarray(positions, dtype=np.float64)
        if x.ndim == 2:
            x = x[np.newaxis]
        if x.ndim != 3:
            raise InputError(f"positions: an array of {x.ndim} dimensions (expected T × N × d)")
        T, N, d = x.shape
        v = None if velocities is None else np.asarray(velocities, dtype=np.float64)
        if v is not None and v.ndim == 2:
            v = v[np.newaxis]
        labels = None
        if species is not None:
            sp = np.asarray(species)
            if sp.ndim != 1:
                raise InputError(f"species: an array of shape {sp.shape} (expected one label per particle)")
            labels = [str(s) for s in sp.tolist()]
        m = None
        if masses is not None:
            if isinstance(masses, dict):
                names = labels if labels is not None else ["0"] * N
                unknown = sorted(set(map(str, masses)) - set(names))
                if unknown:
                    raise InputError(f"masses: no particle has species {unknown[0]!r}")
                missing = sorted(set(names) - set(map(str, masses)))
                if missing:
                    raise InputError(f"masses: no mass for species {missing[0]!r}")
                by_label = {str(k): float(val) for k, val in masses.items()}
                m = [by_label[n] for n in names]
            elif np.ndim(masses) == 0:
                m = [float(masses)] * N
            else:
                m = np.asarray(masses, dtype=np.float64).ravel().tolist()
        edges = None
        if box is not None:
            edges = [float(box)] * d if np.ndim(box) == 0 else np.asarray(box, dtype=np.float64).ravel().tolist()
        steps = None if step is None else np.asarray(step, dtype=np.int64).ravel().tolist()
        if time is None and dt is not None:
            if not (float(dt) > 0 and np.isfinite(dt)):
                raise InputError(f"dt: {dt} is not positive")
            base = np.arange(T) if steps is None else np.asarray(steps)
            time = base * float(dt)
        times = None if time is None else np.asarray(time, dtype=np.float64).ravel().tolist()
        name = _call(_granfd.register_arrays, x, v, labels, m, edges, times, steps, unwrapped, "arrays", "arrays")
        return cls._of_arrays(name, dimension)

    def __fspath__(self):
        return self.path

    def __del__(self):
        if getattr(self, "_registered", False) and _granfd is not None:
            _granfd.release_arrays(self.path)

    def __len__(self):
        return self.info["n_frames"]

    def read(self, first=0, count=None, fields=("position", "velocity")):
        """Frames [first, first + count): {"time", "step", and each field as a T × N × d array}."""
        return _call(_granfd.read, self.path, first, count, list(fields), self._dt, self._dimension)

    @property
    def positions(self):
        return self.read(fields=("position",))["position"]

    @property
    def velocities(self):
        return self.read(fields=("velocity",))["velocity"]

    def __repr__(self):
        i = self.info
        return f"granfd.Trajectory({self.path!r}: {i['n_frames']} frames of {i['n_particles']} particles, d = {i['dimension']})"


def from_arrays(positions, **kwargs):
    """Trajectory.from_arrays: a trajectory from numpy arrays (see there)."""
    return Trajectory.from_arrays(positions, **kwargs)


def from_universe(universe, select="all", start=None, stop=None, step=None, masses=None, unwrapped=None,
                  dimension=None):
    """A trajectory from an MDAnalysis Universe (any format MDAnalysis reads, 2-D runs stored in
    3-D included: a flat axis is dropped as for a file), without writing a file: the atoms of
    `select`, frames [start:stop:step]; positions, velocities when the universe has them, time,
    the box (orthorhombic only), species from the atom types. Masses: the universe's when every
    one is positive (MDAnalysis guesses masses from types for formats without them: pass
    `masses` — a {type: mass} dict, one per atom, or one number — to override). Positions are
    MDAnalysis' (float32, in its length unit); time in its time unit (ps)."""
    atoms = universe.select_atoms(select) if isinstance(select, str) else select
    frames = universe.trajectory[slice(start, stop, step)]
    positions, velocities, times, steps, box = [], [], [], [], None
    has_velocities = True
    for ts in frames:
        positions.append(np.asarray(atoms.positions, dtype=np.float64))
        has_velocities = has_velocities and ts.has_velocities
        if has_velocities:
            velocities.append(np.asarray(atoms.velocities, dtype=np.float64))
        times.append(float(ts.time))
        if "step" in ts.data:
            steps.append(int(ts.data["step"]))
        dims = ts.dimensions
        if dims is not None and box is None:
            if not np.allclose(dims[3:], 90.0):
                raise InputError(f"universe: a triclinic box (angles {list(dims[3:])}); granfd's boxes are orthorhombic")
            box = [float(x) for x in dims[:3]]
    if not positions:
        raise InputError("universe: no frame in the range given")
    if masses is None and hasattr(atoms, "masses") and np.all(np.asarray(atoms.masses) > 0):
        masses = np.asarray(atoms.masses, dtype=np.float64)
    t = np.asarray(times)
    return Trajectory.from_arrays(np.stack(positions), box=box, time=t if np.all(np.diff(t) > 0) else None,
                                  step=steps if len(steps) == len(positions) else None,
                                  species=np.asarray(atoms.types), masses=masses,
                                  velocities=np.stack(velocities) if has_velocities and velocities else None,
                                  unwrapped=unwrapped, dimension=dimension)


def open(path, dt=None, dimension=None):  # noqa: A001 - the module's open, like h5py.File
    """Opens a trajectory (H5MD, LAMMPS dump, extended XYZ) as granfd reads it."""
    return Trajectory(path, dt, dimension)


def _toml(scene):
    """A scene as TOML text: a path, TOML text, or a dict of tables ("species": a list of tables)."""
    if isinstance(scene, dict):
        def value(v):
            if isinstance(v, bool):
                return "true" if v else "false"
            if isinstance(v, str):
                return json.dumps(v)
            if isinstance(v, (list, tuple)):
                return "[" + ", ".join(value(x) for x in v) + "]"
            return repr(float(v)) if isinstance(v, float) else str(v)
        top, tables = [], []
        for key, v in scene.items():
            if isinstance(v, dict):
                tables.append(f"[{key}]\n" + "".join(f"{k} = {value(x)}\n" for k, x in v.items() if not isinstance(x, dict)))
                for k, x in v.items():
                    if isinstance(x, dict):
                        tables.append(f"[{key}.{k}]\n" + "".join(f"{kk} = {value(xx)}\n" for kk, xx in x.items()))
            elif isinstance(v, (list, tuple)) and v and all(isinstance(x, dict) for x in v):
                for x in v:
                    tables.append(f"[[{key}]]\n" + "".join(f"{k} = {value(xx)}\n" for k, xx in x.items()))
            else:
                top.append(f"{key} = {value(v)}\n")
        return "".join(top) + "\n".join(tables)
    return None


def _scene_path(scene, tmp):
    if isinstance(scene, dict) or (isinstance(scene, str) and "\n" in scene):
        path = os.path.join(tmp, "scene.toml")
        with builtins.open(path, "w") as f:
            f.write(_toml(scene) if isinstance(scene, dict) else scene)
        return path
    return os.fspath(scene)


def simulate(scene, output, jobs=None, overwrite=False, realizations=None, progress=True, **set_values):
    """Runs a scene (a path, TOML text or a dict) into `output` (`granfd simulate`); keyword
    arguments override scene values (time__production=100 for time.production). Returns the
    run summary the command prints. With `progress`, the command line's progress bar goes to
    sys.stderr (a notebook shows it; warnings always do)."""
    with tempfile.TemporaryDirectory(prefix="granfd-") as tmp:
        args = ["simulate", _scene_path(scene, tmp), "-o", os.fspath(output)] + ([] if progress else ["-q"])
        if jobs:
            args += ["--jobs", str(jobs)]
        if overwrite:
            args.append("--overwrite")
        if realizations:
            args += ["--realizations", realizations]
        for key, v in set_values.items():
            args += ["--set", key.replace("__", ".") + "=" + (json.dumps(v) if isinstance(v, str) else str(v).lower()
                                                               if isinstance(v, bool) else str(v))]
        return _run(args, progress)


def measure(scene, targets, output, jobs=None, max_time=None, overwrite=False, progress=True, **options):
    """Realizations of a scene until every target is met (`granfd measure`): targets as
    {"einstein_ratio": 0.01, "global_einstein": "5sigma"}; returns the Result of measure.json
    (its "measure" member: met, stopped, realizations). With `progress`, a line per round on
    sys.stderr."""
    with tempfile.TemporaryDirectory(prefix="granfd-") as tmp:
        args = ["measure", _scene_path(scene, tmp), "-o", os.fspath(output)] + ([] if progress else ["-q"])
        for name, goal in targets.items():
            args += ["--target", f"{name}={goal}"]
        if jobs:
            args += ["--jobs", str(jobs)]
        if max_time:
            args += ["--max-time", str(max_time)]
        if overwrite:
            args.append("--overwrite")
        args += _options(options)
        _run(args, progress)
    with builtins.open(os.path.join(os.fspath(output), "measure.json")) as f:
        document = json.load(f)
    result = Result(document)
    result.measure = document.get("measure")
    return result
