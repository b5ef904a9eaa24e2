"""Figures in the paper's layout (same variables on the same axes), for the book.

Only this module imports matplotlib.  Each function returns the ``Figure``.
"""

from __future__ import annotations

from typing import Mapping, Sequence

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

from .aero import DEG, PolynomialAero

__all__ = [
    "aero_curves",
    "equilibrium_panels",
    "boundary_plot",
    "time_histories",
    "compare_histories",
    "still_3d",
]


def aero_curves(params, aero=None, alpha_max_deg: float = 40.0, title="Figure 2"):
    """C_N and C_T against α (Fig. 2)."""
    aero = PolynomialAero.from_params(params) if aero is None else aero
    a = np.linspace(0.0, alpha_max_deg, 401)
    cn, ct = aero.coefficients(a * DEG)
    fig, ax = plt.subplots(1, 2, figsize=(9, 3.4), constrained_layout=True)
    ax[0].plot(a, cn)
    ax[0].set(xlabel=r"$\alpha$ [deg]", ylabel=r"$C_N$")
    ax[1].plot(a, ct)
    ax[1].set(xlabel=r"$\alpha$ [deg]", ylabel=r"$C_T$")
    for x in ax:
        x.axvline(aero.alpha_trim / DEG, color="0.6", ls=":")
        x.grid(alpha=0.3)
    fig.suptitle(title)
    return fig


def equilibrium_panels(df: pd.DataFrame, x: str, xlabel: str, title: str, ref: pd.DataFrame | None = None):
    """V, α and θ of an :func:`~parachute.equilibrium.equilibrium_sweep` (Figs. 3-5)."""
    fig, ax = plt.subplots(1, 3, figsize=(11, 3.3), constrained_layout=True)
    for a, col, lab in zip(ax, ("V", "alpha_deg", "theta_deg"), ("V [m/s]", r"$\alpha$ [deg]", r"$\theta$ [deg]")):
        a.plot(df[x], df[col], label="Eaton")
        if ref is not None:
            a.plot(ref[x], ref[col], "--", label="White-Wolf")
        a.set(xlabel=xlabel, ylabel=lab)
        a.grid(alpha=0.3)
    if ref is not None:
        ax[0].legend()
    fig.suptitle(title)
    return fig


def boundary_plot(df: pd.DataFrame, x: str, xlabel: str, title: str):
    """Minimum C_Nα against density or k (Figs. 6-7)."""
    fig, ax = plt.subplots(figsize=(5.5, 3.6), constrained_layout=True)
    ax.plot(df[x], df["cn_alpha_min"], "o-", ms=3)
    ax.fill_between(df[x], df["cn_alpha_min"], df["cn_alpha_min"].max() * 1.2, alpha=0.08, label="stable")
    ax.set(xlabel=xlabel, ylabel=r"minimum $C_{N_\alpha}$ [1/deg]", title=title)
    ax.grid(alpha=0.3)
    ax.legend(loc="lower right")
    return fig


def time_histories(
    frames: Mapping[str, pd.DataFrame],
    columns: Sequence[str],
    labels: Sequence[str] | None = None,
    title: str = "",
    x: str = "t",
    xlabel: str = "t [s]",
):
    """One panel per column, one line per run (Figs. 8-12, 14-17)."""
    labels = list(columns) if labels is None else list(labels)
    fig, axes = plt.subplots(len(columns), 1, figsize=(7.5, 1.9 * len(columns) + 0.6), sharex=True,
                             constrained_layout=True, squeeze=False)  # fmt: skip
    for ax, col, lab in zip(axes[:, 0], columns, labels):
        for name, df in frames.items():
            ax.plot(df[x], df[col], lw=1.1, label=name)
        ax.set_ylabel(lab)
        ax.grid(alpha=0.3)
    axes[-1, 0].set_xlabel(xlabel)
    if len(frames) > 1:
        axes[0, 0].legend(fontsize=8)
    fig.suptitle(title)
    return fig


def compare_histories(frames: Mapping[str, pd.DataFrame], title: str):
    """θ, u and w of the Table 3 run (Figs. 18-20 in one figure)."""
    return time_histories(
        frames, ["theta_deg", "u", "w"], [r"$\theta$ [deg]", "u [m/s]", "w [m/s]"], title=title
    )


def still_3d(frames: Mapping[str, pd.DataFrame], length: float, every: int = 10, t_from: float = 0.0,
             title: str = ""):  # fmt: skip
    """A still of the 3D motion: the path of O and the canopy-to-payload axis.

    Parameters
    ----------
    frames : mapping
        ``{name: Trajectory.to_frame()}``.
    length : float
        Drawn length of the body z axis (z_CG, say) [m].
    every : int
        Draw the axis at every ``every``-th sample.
    t_from : float
        Start time of the still [s].
    """
    from .dynamics import euler_to_dcm

    fig = plt.figure(figsize=(6, 5.5))
    ax = fig.add_subplot(projection="3d")
    for k, (name, df) in enumerate(frames.items()):
        sel = df[df.t >= t_from]
        pos = np.c_[sel.north, sel.east, sel.h]
        ang = np.radians(sel[["phi_deg", "theta_deg", "psi_deg"]].to_numpy())
        for i in range(0, len(sel), every):
            z = euler_to_dcm(*ang[i])[:, 2] * length  # NED components of body z
            ax.plot([pos[i, 0], pos[i, 0] + z[0]], [pos[i, 1], pos[i, 1] + z[1]],
                    [pos[i, 2], pos[i, 2] - z[2]], color=f"C{k}", lw=0.7, alpha=0.8)  # fmt: skip
        ax.plot(pos[:, 0], pos[:, 1], pos[:, 2], color=f"C{k}", lw=1.2, label=name)
    ax.set(xlabel="north [m]", ylabel="east [m]", zlabel="altitude [m]", title=title)
    if len(frames) > 1:
        ax.legend(fontsize=8)
    return fig
