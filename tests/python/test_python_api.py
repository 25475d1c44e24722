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


def estimates(result, quantities, observables_species=None):
    """{species: {quantity: value}} of a Result, for comparing two routes to the same numbers."""
    return {s: {q: (result.species[s][q] or {}).get("value") for q in quantities} for s in result.species}


def test_arrays_in_give_the_numbers_of_the_file(run):
    # The run's own arrays through from_arrays: the same T_s and D_s as the file, to rounding
    # (the same doubles in, the same code after the reader).
    t = granfd.open(run)
    frames = t.read()
    i = t.info
    arrays = granfd.Trajectory.from_arrays(frames["position"], velocities=frames["velocity"], box=i["box"],
                                           time=frames["time"], step=frames["step"],
                                           species=np.asarray(i["species_names"])[i["species"]], masses=i["mass"],
                                           unwrapped=False)
    assert arrays.info["n_frames"] == 401 and arrays.info["dimension"] == 2
    assert list(arrays.info["species_names"]) == ["A", "B"]
    np.testing.assert_array_equal(arrays.read(3, 2)["position"], frames["position"][3:5])
    a = granfd.analyze(arrays, observables=["temperature", "msd"])
    f = granfd.analyze(run, observables=["temperature", "msd"])
    for s in ("A", "B"):
        for q in ("temperature", "diffusion"):
            assert a.species[s][q]["value"] == pytest.approx(f.species[s][q]["value"], rel=1e-12), (s, q)
            assert a.species[s][q]["error"] == pytest.approx(f.species[s][q]["error"], rel=1e-12), (s, q)
    assert a.to_dict()["files"] == [arrays.path]


def test_a_dict_of_masses_and_dt(run):
    x = np.random.default_rng(3).uniform(0, 10, size=(50, 20, 2)).cumsum(axis=0) * 0.01
    t = granfd.from_arrays(x, dt=0.5, species=[1] * 10 + [2] * 10, masses={"1": 1.0, "2": 2.0})
    assert t.info["time"][-1] == pytest.approx(24.5)
    assert list(t.info["mass"][:10]) == [1.0] * 10 and list(t.info["mass"][10:]) == [2.0] * 10
    assert t.info["box"] == []  # no box: open, nothing to unwrap
    r = granfd.msd(t)
    assert r.species["1"]["diffusion"]["value"] > 0


@pytest.mark.parametrize("kwargs, message", [
    (dict(positions=np.zeros(5)), "positions: an array of 1 dimensions"),
    (dict(positions=np.zeros((2, 3, 4))), r"positions: has d = 4"),
    (dict(positions=np.where(np.arange(12).reshape(2, 3, 2) == 7, np.nan, 1.0)), r"positions\[1, 0, 1\] is nan"),
    (dict(positions=np.ones((2, 3, 2)), velocities=np.ones((2, 3, 3))), "velocities: not of the positions' shape"),
    (dict(positions=np.ones((2, 3, 2)), species=[0, 1]), "species: 2 labels for N = 3"),
    (dict(positions=np.ones((2, 3, 2)), masses=[1.0, -2.0, 1.0]), r"masses\[1\] is -2"),
    (dict(positions=np.ones((2, 3, 2)), masses={"A": 1.0}), "masses: no particle has species 'A'"),
    (dict(positions=np.ones((2, 3, 2)), box=[5.0, 0.0]), r"box\[1\] is 0"),
    (dict(positions=np.ones((2, 3, 2)), box=[5.0]), "box: 1 edges for d = 2"),
    (dict(positions=np.ones((3, 3, 2)), time=[0.0, 1.0, 1.0]), r"time\[2\] = 1 does not increase"),
    (dict(positions=np.ones((3, 3, 2)), dt=-1.0), "dt: -1.0 is not positive"),
])
def test_bad_arrays_raise_an_input_error_naming_the_argument(kwargs, message):
    positions = kwargs.pop("positions")
    with pytest.raises(granfd.InputError, match=message):
        granfd.from_arrays(positions, **kwargs)


def test_an_mdanalysis_universe_gives_the_numbers_of_the_file_path():
    # LAMMPS' 2-D dump read by MDAnalysis (3-D, z flat; float32 positions; its dt is per frame:
    # 1000 steps of 0.001) against granfd reading the file. MDAnalysis rounds to float32 (a
    # relative 6e-8): T_s within 1e-6, D_s within 1e-4 (|x| ≤ 100 moves a displacement by 1e-5,
    # B ≥ 0.1 at the fit's lags).
    import warnings
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        import MDAnalysis as mda
        dump = os.path.join(SAMPLES, "lammps", "dump.unwrapped.lammpstrj")
        u = mda.Universe(dump, format="LAMMPSDUMP", topology_format="LAMMPSDUMP", dt=1.0)
    t = granfd.from_universe(u)
    assert t.info["dimension"] == 2 and t.info["n_particles"] == 400 and t.info["n_frames"] == 21
    assert any("flat" in w for w in t.info["warnings"]) and any("unwrapped" in w for w in t.info["warnings"])
    mass = {"1": 1.0, "2": 3.0}
    via_universe = granfd.analyze(t, mass=mass, observables=["temperature", "msd"])
    via_path = granfd.analyze(dump, dt=0.001, mass=mass, observables=["temperature", "msd"])
    for s in ("1", "2"):
        assert via_universe.species[s]["temperature"]["value"] == pytest.approx(
            via_path.species[s]["temperature"]["value"], rel=1e-6)
        assert via_universe.species[s]["diffusion"]["value"] == pytest.approx(
            via_path.species[s]["diffusion"]["value"], rel=1e-4)
        assert via_universe.species[s]["diffusion"]["error"] == pytest.approx(
            via_path.species[s]["diffusion"]["error"], rel=1e-3)


def test_the_figures_draw_what_the_result_holds(run, tmp_path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import granfd.plot
    r = granfd.analyze(run)
    fig, axes = plt.subplots(1, 3, figsize=(12, 4))
    assert granfd.plot.einstein(r, ax=axes[0]) is axes[0]
    granfd.plot.fd_ratio(r, ax=axes[1])
    granfd.plot.msd(r, ax=axes[2])
    # χ_s against B_s: per species its points and the line of slope 1/(2T_s)
    slope = [l for l in axes[0].get_lines() if l.get_linestyle() == "-" and len(l.get_xdata()) > 2]
    T_A = r.species["A"]["temperature"]["value"]
    x, y = slope[0].get_xdata(), slope[0].get_ydata()
    assert y[-1] / x[-1] == pytest.approx(1 / (2 * T_A))
    # the MSD's fit line lies on the curve inside its window (the fit is good: D_A unflagged)
    fit = r.fits["diffusion"]["A"]
    line = [l for l in axes[2].get_lines() if l.get_xdata()[0] == pytest.approx(fit["begin"])][0]
    B = r.series["msd_A"]
    k = int(round(fit["end"] / (B["lag_time"][1] - B["lag_time"][0])))
    assert line.get_ydata()[-1] == pytest.approx(B["value"][k], rel=0.05)
    fig.savefig(tmp_path / "figures.png")
    with pytest.raises(ValueError, match="response_correlation .* no such curves"):
        granfd.plot.response_correlation(r)
    kicked = dict(SCENE, measurements=["temperature", "response"],
                  perturbation={"kick": {"amplitude": 0.05, "mode": 1, "interval": 5.0}})
    granfd.simulate(kicked, tmp_path / "kicked.h5")
    rc = granfd.analyze(tmp_path / "kicked.h5")
    ax = granfd.plot.response_correlation(rc)
    assert len(ax.collections) > 0
    granfd.plot.fd_ratio(rc, relation="response")


def test_progress_and_warnings_reach_python_stderr(tmp_path, capsys):
    # A notebook shows sys.stderr: simulate's bar and the analyses' warnings go there as they come.
    granfd.simulate(dict(SCENE, time={"dt": 0.05, "equilibration": 1.0, "production": 20.0}), tmp_path / "p.h5")
    err = capsys.readouterr().err
    assert "realization 0 [" in err  # redrawn at most five times a second: a short run shows its start
    granfd.simulate(dict(SCENE, time={"dt": 0.05, "equilibration": 1.0, "production": 20.0}), tmp_path / "q.h5",
                    progress=False)
    assert "realization" not in capsys.readouterr().err
    granfd.analyze(tmp_path / "p.h5", observables=["msd"])  # 20 time units: D has no linear regime
    assert "warning: D_A: no linear regime" in capsys.readouterr().err
