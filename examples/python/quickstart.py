"""The quickstart in Python, as a notebook would run it (run by ctest through pytest): simulate the
paper's Fig. 1(a) mixture, analyse it, print the verdicts, and draw χ_s against B_s with the
slopes 1/(2T_s) that the Einstein relation predicts. Usage: python3 quickstart.py [OUT_DIR]."""
import os
import sys
import tempfile

import granfd

HERE = os.path.dirname(os.path.abspath(__file__))


def run(out_dir):
    run_file = os.path.join(out_dir, "run.h5")
    granfd.simulate(os.path.join(HERE, "..", "quickstart", "scene.toml"), run_file, overwrite=True,
                    time__production=500.0)
    result = granfd.analyze(run_file)
    for check in result.checks:
        print(check["text"])
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return result
    fig, ax = plt.subplots(figsize=(5, 4))
    for name, colour in zip(result.species, ("tab:blue", "tab:red")):
        B, chi = result.series[f"msd_{name}"], result.series[f"chi_{name}"]
        n = min(len(B["value"]), len(chi["value"]))
        ax.errorbar(B["value"][:n], chi["value"][:n], yerr=chi["error"][:n], fmt=".", color=colour, label=name)
        T = result.species[name]["temperature"]["value"]
        ax.plot(B["value"][:n], B["value"][:n] / (2 * T), color=colour, lw=1)  # χ = B/(2T_s)
    ax.set_xlabel("B_s(t)"), ax.set_ylabel("χ_s(t)"), ax.legend(title="species, slope 1/(2T_s)")
    fig.savefig(os.path.join(out_dir, "einstein.png"), dpi=100)
    return result


def test_quickstart_in_python(tmp_path):
    result = run(str(tmp_path))
    assert any(c["subject"] == "A" and c["relation"] == "D/mu = T" for c in result.checks)
    assert os.path.exists(tmp_path / "einstein.png") or "matplotlib" not in sys.modules


if __name__ == "__main__":
    out = sys.argv[1] if len(sys.argv) > 1 else tempfile.mkdtemp(prefix="granfd-quickstart-")
    run(out)
    print("figure:", os.path.join(out, "einstein.png"))
