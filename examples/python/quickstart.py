"""The quickstart in Python, as a notebook would run it (run by ctest through pytest): simulate the
paper's Fig. 1(a) mixture, analyse it, print the verdicts, and draw with granfd.plot χ_s against
B_s with the slopes 1/(2T_s) that the Einstein relation predicts, the FD ratio against the lag
and the MSD with its fit. Usage: python3 quickstart.py [OUT_DIR]."""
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
    from granfd import plot
    fig, axes = plt.subplots(1, 3, figsize=(14, 4))
    plot.einstein(result, ax=axes[0])  # χ_s against B_s, slopes 1/(2T_s)
    plot.fd_ratio(result, ax=axes[1])  # 2T_s χ_s/B_s against the lag: 1 where D/μ = T
    plot.msd(result, ax=axes[2])       # B_s(τ) with the D fit's window and line
    fig.tight_layout()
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
