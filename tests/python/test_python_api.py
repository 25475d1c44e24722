"""granfd in Python (pytest, run by ctest with PYTHONPATH=<build>/python): every analysis through
Python equals the command line's JSON (to 1e-12, run by the executable in a subprocess), arrays
come out with their shapes and equal h5py's reading of the file, bad input raises the exception
of its kind with the command line's message, a scene given as a dict runs."""
import json
import os
import subprocess

import h5py
import numpy as np
import pytest

import granfd

GRANFD = os.environ["GRANFD_BINARY"]
SAMPLES = os.environ["GRANFD_SAMPLES"]

SCENE = {
    "method": "dsmc-homogeneous", "dimension": 2, "seed": 5,
    "measurements": ["temperature", "msd", "zero-field-mobility"],
    "box": {"number_density": 0.1},
    "species": [{"name": "A", "count": 100, "mass": 1.0}, {"name": "B", "count": 100, "mass": 3.0}],
    "restitution": {"AA": 0.3, "AB": 0.5, "BB": 0.7},
    "thermostat": {"kind": "white-noise", "xi0_squared": 0.01},
    "time": {"dt": 0.05, "equilibration": 20.0, "production": 200.0},
    "output": {"interval": 0.5},
}


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    path = tmp_path_factory.mktemp("py") / "run.h5"
    granfd.simulate(SCENE, path)
    return path


def cli_json(tmp_path, *args):
    out = tmp_path / "cli.json"
    subprocess.run([GRANFD, *map(str, args), "--json", str(out)], check=True, capture_output=True)
    return json.loads(out.read_text())


def same_as_cli(tmp_path, python_call, *args):
    """The command line's JSON, or its refusal: the same exception kind and message."""
    out = tmp_path / "cli.json"
    done = subprocess.run([GRANFD, *map(str, args), "--json", str(out)], capture_output=True, text=True)
    if done.returncode != 0:
        kind = {2: granfd.InputError, 3: granfd.FormatError, 4: granfd.RunError}[done.returncode]
        with pytest.raises(kind) as raised:
            python_call()
        assert "granfd: " + str(raised.value) == done.stderr.strip().splitlines()[-1]
        return
    same(python_call().to_dict(), json.loads(out.read_text()))


def same(a, b, path="$"):
    if isinstance(a, dict):
        assert set(a) == set(b), path
        for k in a:
            if k != "granfd_version":
                same(a[k], b[k], f"{path}.{k}")
    elif isinstance(a, list):
        assert len(a) == len(b), path
        for i, (x, y) in enumerate(zip(a, b)):
            same(x, y, f"{path}[{i}]")
    elif isinstance(a, float) and isinstance(b, float):
        assert a == pytest.approx(b, rel=1e-12, abs=1e-300), path
    else:
        assert a == b, path


@pytest.mark.parametrize("name", [a[0] for a in granfd.analyses()] + ["analyze", "fdr"])
def test_every_analysis_equals_the_command_line(run, tmp_path, name):
    same_as_cli(tmp_path, lambda: getattr(granfd, name)(run), name, run)


def test_options_are_the_command_line_flags(run, tmp_path):
    r = granfd.analyze(run, observables=["temperature", "msd"], max_lag=10, blocks=4, window=(50, None))
    same(r.to_dict(), cli_json(tmp_path, "analyze", run, "--observables", "temperature,msd", "--max-lag", 10,
                               "--blocks", 4, "--window", "50:"))
    assert isinstance(r.series["msd_A"]["value"], np.ndarray)
    assert r.series["msd_A"]["lag_time"][-1] == pytest.approx(10)


def test_a_foreign_file_with_reader_options(tmp_path):
    dump = os.path.join(SAMPLES, "lammps", "dump.unwrapped.lammpstrj")
    same(granfd.msd(dump, dt=0.001, blocks=2).to_dict(), cli_json(tmp_path, "msd", dump, "--dt", 0.001, "--blocks", 2))


def test_trajectories_are_numpy_arrays_equal_to_the_file(run):
    t = granfd.open(run)
    assert len(t) == t.info["n_frames"] == 401
    frames = t.read(10, 5)
    assert frames["position"].shape == (5, 200, 2) and frames["velocity"].shape == (5, 200, 2)
    with h5py.File(run) as f:
        np.testing.assert_array_equal(frames["position"], f["/particles/all/position/value"][10:15])
        np.testing.assert_array_equal(frames["velocity"], f["/particles/all/velocity/value"][10:15])
        np.testing.assert_array_equal(frames["time"], f["/particles/all/position/time"][10:15])
    assert list(t.info["species_names"]) == ["A", "B"]
    assert t.info["mass"].shape == (200,)


def test_bad_input_raises_the_exception_of_its_kind(run, tmp_path):
    with pytest.raises(granfd.FormatError, match="nope.h5: no such file"):
        granfd.analyze(tmp_path / "nope.h5")
    with pytest.raises(granfd.InputError, match="'bogus' is not one of temperature, msd"):
        granfd.analyze(run, observables="bogus")
    with pytest.raises(ValueError):  # an InputError is a ValueError
        granfd.msd(run, max_lag=-1)
    with pytest.raises(granfd.InputError, match="fields: 'speed' is not one of"):
        granfd.open(run).read(fields=["speed"])
    bad = dict(SCENE, restitution={"AA": 1.3, "AB": 0.5, "BB": 0.7})
    with pytest.raises(granfd.InputError, match=r"\[restitution\] AA = 1.3 is outside \[0, 1\]"):
        granfd.simulate(bad, tmp_path / "bad.h5")


def test_a_scene_as_toml_text_with_overrides(tmp_path):
    text = open(os.path.join(os.path.dirname(__file__), "..", "..", "examples", "quickstart", "scene.toml")).read()
    granfd.simulate(text, tmp_path / "q.h5", time__production=20.0, seed=9)
    assert granfd.info(tmp_path / "q.h5")["n_frames"] == 21
