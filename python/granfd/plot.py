"""Figures of a granfd Result with matplotlib, each drawn on a given `ax` (a new figure when None)
and returning it; species in the same colours in every figure (matplotlib's C0, C1, …; the
global quantities in grey). Curves carry their error bars; a line the FD relation predicts is
drawn with the measured T_s, so a panel shows both what was measured and what equality means.

    import granfd, granfd.plot
    r = granfd.analyze("run.h5")
    granfd.plot.einstein(r)                 # χ_s against B_s, slopes 1/(2 T_s) (the paper's Fig. 1)
    granfd.plot.response_correlation(r)     # 2 m_s R_s against m_s C_s, slopes 1/T_s (Fig. 5)
    granfd.plot.fd_ratio(r)                 # 2 T_s χ_s(τ)/B_s(τ) against τ, its error band, 1
    granfd.plot.msd(r)                      # B_s(τ), the D fit's window and line 2D_s(τ − τ_c)
"""
import numpy as np

__all__ = ["einstein", "response_correlation", "fd_ratio", "msd", "colour"]


def colour(result, name):
    """The colour of a species (by its order in the result), grey for "global"."""
    names = list(result.species)
    return "0.4" if name not in names else f"C{names.index(name) % 10}"


def _axes(ax):
    if ax is None:
        import matplotlib.pyplot as plt
        _, ax = plt.subplots(figsize=(5, 4))
    return ax


def _names(result, species, with_global=False):
    names = list(result.species) if species is None else list(species)
    if with_global and species is None:
        names.append("global")
    return names


def _temperature(result, name):
    e = result.global_.get("temperature") if name == "global" else result.species[name].get("temperature")
    return None if e is None else e["value"]


def _pair(result, x_name, y_name):
    """Two curves of one species cut to their common lags with values at both."""
    x, y = result.series.get(x_name), result.series.get(y_name)
    if x is None or y is None:
        return None
    n = min(len(x["value"]), len(y["value"]))
    keep = np.isfinite(x["value"][:n]) & np.isfinite(y["value"][:n])
    return {k: v[:n][keep] for k, v in x.items()}, {k: v[:n][keep] for k, v in y.items()}


def _missing(what, result):
    have = ", ".join(result.series) or "none"
    raise ValueError(f"{what}: the result has no such curves (it holds: {have}); analyse with those observables")


def _fd_pairs(result, ax, species, x_name, y_name, scales, slope, what, labels):
    """y_s against x_s (each curve scaled by scales(mass)), with the line of slope(T_s) that the FD
    relation predicts: the construct of both of the paper's FD figures."""
    ax = _axes(ax)
    drawn = False
    for name in _names(result, species):
        pair = _pair(result, f"{x_name}_{name}", f"{y_name}_{name}")
        if pair is None:
            continue
        x, y = pair
        sx, sy = scales(result.species[name]["mass"])
        c = colour(result, name)
        ax.errorbar(sx * x["value"], sy * y["value"], xerr=sx * x["error"], yerr=sy * y["error"], fmt=".", ms=3,
                    color=c, label=name)
        T = _temperature(result, name)
        if T:
            ax.plot(sx * x["value"], sx * x["value"] * slope(T), color=c, lw=1)
        drawn = True
    if not drawn:
        _missing(what, result)
    ax.set_xlabel(labels[0])
    ax.set_ylabel(labels[1])
    ax.legend(title=labels[2])
    return ax


def einstein(result, ax=None, species=None):
    """χ_s(t) against B_s(t), with the lines χ = B/(2T_s) the Einstein relation predicts."""
    return _fd_pairs(result, ax, species, "msd", "chi", lambda m: (1.0, 1.0), lambda T: 1 / (2 * T),
                     "einstein (msd and mobility)", (r"$B_s(t)$", r"$\chi_s(t)$", r"species; lines: slope $1/(2T_s)$"))


def response_correlation(result, ax=None, species=None):
    """2 m_s R_s(t) against m_s C_s(t), with the lines of slope 1/T_s that R = C/(2T) predicts."""
    return _fd_pairs(result, ax, species, "correlation", "response", lambda m: (m, 2 * m), lambda T: 1 / T,
                     "response_correlation (response)",
                     (r"$m_s C_s(t)$", r"$2 m_s R_s(t)$", r"species; lines: slope $1/T_s$"))


def fd_ratio(result, ax=None, species=None, relation="einstein"):
    """The FD ratio against the lag, 1 where the relation holds: 2T_s χ_s(τ)/B_s(τ) ("einstein")
    or 2T_s R_s(τ)/C_s(τ) ("response"), with the band of one standard error. The band takes the
    two curves' errors as independent (and T_s's): an upper bound when they are positively
    correlated, as they are over the same origins; the jackknifed ratios of the table are exact."""
    ax = _axes(ax)
    num, den = ("chi", "msd") if relation == "einstein" else ("response", "correlation")
    drawn = False
    for name in _names(result, species, with_global=relation == "einstein"):
        pair = _pair(result, f"{den}_{name}", f"{num}_{name}")
        T = _temperature(result, name)
        if pair is None or not T:
            continue
        d, n = pair
        ok = np.abs(d["value"]) > 0
        tau = n["lag_time"][ok]
        ratio = 2 * T * n["value"][ok] / d["value"][ok]
        e_T = (result.global_ if name == "global" else result.species[name])["temperature"]["error"] / T
        rel = np.sqrt((n["error"][ok] / n["value"][ok]) ** 2 + (d["error"][ok] / d["value"][ok]) ** 2 + e_T ** 2)
        c = colour(result, name)
        ax.plot(tau, ratio, color=c, lw=1.2, label=name)
        ax.fill_between(tau, ratio * (1 - rel), ratio * (1 + rel), color=c, alpha=0.25, lw=0)
        drawn = True
    if not drawn:
        _missing(f"fd_ratio ({relation})", result)
    ax.axhline(1.0, color="k", lw=0.8, ls="--")
    ax.set_xlabel(r"lag $\tau$")
    ax.set_ylabel(r"$2T_s\chi_s/B_s$" if relation == "einstein" else r"$2T_s R_s/C_s$")
    ax.legend(title="species; band: one standard error")
    return ax


def msd(result, ax=None, species=None):
    """B_s(τ) (per axis: ⟨|Δr|²⟩/d) with its error bars, the window of the D fit shaded and its
    line 2D_s(τ − τ_c)."""
    ax = _axes(ax)
    fits = result.fits.get("diffusion", {})
    drawn = False
    for name in _names(result, species, with_global=True):
        B = result.series.get(f"msd_{name}")
        if B is None:
            continue
        c = colour(result, name)
        ax.errorbar(B["lag_time"], B["value"], yerr=B["error"], fmt=".", ms=3, color=c, label=name)
        fit = fits.get(name)
        D = (result.global_ if name == "global" else result.species[name]).get("diffusion")
        if fit and D:
            t = np.linspace(fit["begin"], fit["end"], 50)
            ax.plot(t, 2 * D["value"] * (t - fit["crossover"]), color=c, lw=1.5)
            ax.axvspan(fit["begin"], fit["end"], color=c, alpha=0.08, lw=0)
        drawn = True
    if not drawn:
        _missing("msd", result)
    ax.set_xlabel(r"lag $\tau$")
    ax.set_ylabel(r"$B_s(\tau) = \langle|\Delta r|^2\rangle/d$")
    ax.legend(title=r"species; lines: $2D_s(\tau-\tau_c)$ over the fit window")
    return ax
