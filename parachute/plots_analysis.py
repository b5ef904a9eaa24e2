"""Figures of the analyses beyond the paper: the stability atlas and Sobol' indices.

A plotting module beside :mod:`parachute.plots` (the physics and analysis modules
never import matplotlib).  Each function returns the ``Figure``.
"""

from __future__ import annotations

from typing import Sequence

import matplotlib.pyplot as plt
import numpy as np

__all__ = ["atlas_plot", "paper_cases", "indices_plot"]


def paper_cases() -> dict:
    """The paper's cases as parameter sets to mark on an atlas.

    Returns
    -------
    dict
        ``{"baseline (rho = 1)": Parachute, "Mars ringsail": Parachute}``: the Table 1
        baseline at the Section IV density of 1 kg/m^3 and the Tables 4-6 ringsail.
    """
    from .presets import get_preset
    from .simulate import SECTION4_DENSITY

    return {
        r"baseline ($\rho$ = 1)": get_preset("baseline").params.replace(density=SECTION4_DENSITY),
        "Mars ringsail": get_preset("mars-ringsail").params,
    }


def atlas_plot(atlas, ax=None, cases: dict | None = None, levels: int = 14, title: str | None = None):
    """Filled contours of the minimum C_Nα, lateral-unstable cells hatched, paper cases marked.

    Parameters
    ----------
    atlas : parachute.atlas.Atlas
        The map.
    ax : matplotlib.axes.Axes, optional
        Where to draw (a new figure otherwise).
    cases : dict, optional
        ``{label: Parachute}`` to mark at their own (x, y) values when inside the
        map (default :func:`paper_cases`).
    levels : int
        Number of contour levels.
    title : str, optional
        Axes title.

    Returns
    -------
    matplotlib.figure.Figure
    """
    if ax is None:
        fig, ax = plt.subplots(figsize=(6.4, 4.6), constrained_layout=True)
    else:
        fig = ax.figure
    xv, yv = atlas.x.values, atlas.y.values
    cn = np.ma.masked_invalid(atlas.cn_alpha_min)
    if cn.count():
        cs = ax.contourf(xv, yv, cn, levels=levels, cmap="viridis")
        fig.colorbar(cs, ax=ax, label=r"minimum $C_{N_\alpha}$ [1/deg]")
    unstable = (atlas.lateral == "unstable").astype(float)
    divergent = (atlas.lateral == "divergent").astype(float)
    noglide = (atlas.lateral == "no-glide").astype(float)
    for mask, hatch, label in ((unstable, "//", "laterally unstable (coning)"),
                               (divergent, "xx", "lateral divergence (c2 < 0)"),
                               (noglide, "..", "no glide at this C_Na")):  # fmt: skip
        if mask.any():
            ax.contourf(xv, yv, mask, levels=[0.5, 1.5], colors="none", hatches=[hatch])
            ax.contour(xv, yv, mask, levels=[0.5], colors="k", linewidths=0.6)
            ax.fill([], [], facecolor="none", edgecolor="k", hatch=hatch, label=label)
    if np.ma.count_masked(cn):
        ax.contourf(xv, yv, np.isnan(atlas.cn_alpha_min).astype(float), levels=[0.5, 1.5], colors=["0.85"])
    cases = paper_cases() if cases is None else cases
    for (label, p), mk in zip(cases.items(), ("*", "D", "o", "s")):
        px, py = getattr(p, atlas.x.name), getattr(p, atlas.y.name)
        if min(xv) <= px <= max(xv) and min(yv) <= py <= max(yv):
            ax.plot(px, py, mk, color="tab:red", ms=10, mec="w", label=label)
    ax.set(xlabel=atlas.x.name, ylabel=atlas.y.name)
    if title:
        ax.set_title(title)
    if ax.get_legend_handles_labels()[0]:
        ax.legend(loc="best", fontsize=8, framealpha=0.9)
    return fig


def indices_plot(results: Sequence, titles: Sequence[str] | None = None, mark: Sequence[str] = ()):
    """Bar charts of first-order and total Sobol' indices with their intervals, one panel each.

    Parameters
    ----------
    results : sequence of parachute.sensitivity.SobolResult
        One result per output.
    titles : sequence of str, optional
        Panel titles (default the output names).
    mark : sequence of str
        Input names whose labels are drawn in red with a star (e.g. the unprinted ones).

    Returns
    -------
    matplotlib.figure.Figure
    """
    n = len(results)
    fig, axes = plt.subplots(1, n, figsize=(3.6 * n + 0.6, 3.8), constrained_layout=True, squeeze=False)
    for k, (ax, res) in enumerate(zip(axes[0], results)):
        names = list(res.names)
        pos = np.arange(len(names))
        ax.barh(pos - 0.2, res.S1, 0.4, xerr=res.S1_conf, label="first order $S_1$", color="tab:blue")
        ax.barh(pos + 0.2, res.ST, 0.4, xerr=res.ST_conf, label="total $S_T$", color="tab:orange")
        ax.set_yticks(pos, [f"{n} *" if n in mark else n for n in names])
        for lab, name in zip(ax.get_yticklabels(), names):
            if name in mark:
                lab.set_color("tab:red")
        ax.invert_yaxis()
        ax.axvline(0, color="0.5", lw=0.8)
        ax.set_xlim(-0.05, 1.05)
        ax.set_title(titles[k] if titles else res.output)
        ax.grid(axis="x", alpha=0.3)
    axes[0][0].legend(loc="lower right", fontsize=8)
    return fig
