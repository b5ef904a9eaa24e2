"""Figures in the paper's layout (same variables on the same axes), for the book.

Only this module imports matplotlib.  Each function returns the ``Figure``.
"""

from __future__ import annotations

from typing import Mapping, Sequence

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

from ..model.aero import DEG, PolynomialAero

__all__ = [
    "body_frame",
    "aero_curves",
    "equilibrium_panels",
    "boundary_plot",
    "time_histories",
    "compare_histories",
    "still_3d",
    "STILL_COLORS",
]
#: The runs' colours in a still, in the order the embedded viewer gives them
#: (``parachute.viewer.web.RUN_COLORS``: tab10 without its orange, the canopy's colour).
STILL_COLORS = ("tab:blue", "tab:green", "tab:purple", "tab:red", "tab:brown", "tab:pink", "tab:gray", "tab:cyan")


def body_frame(params, equilibrium, canopy_mass: float, title: str = "Fig. 1"):
    """The body-fixed frame drawn from the model's own geometry (Fig. 1).

    Drawn in the x-z plane of the body axes: the canopy as a hemispherical shell of
    radius D_P/2 centred on O (the centre of pressure), the suspension lines, the
    centre of mass at z_CG and the payload at L = m z_CG / (m - m_c) (the lumped
    model of :func:`parachute.systems.presets.lumped_inertia`), the x and z axes (y into the
    page), the velocity of O with its components (u, w) and α, and the local vertical
    at θ from the body axis.

    Parameters
    ----------
    params : Parachute
        Geometry: ``diameter``, ``z_cg``, ``mass``.
    equilibrium : Equilibrium
        The glide whose velocity and θ are drawn.
    canopy_mass : float
        Canopy and lines mass m_c [kg], which places the payload.
    title : str
        Figure title.
    """
    from matplotlib.patches import Arc, FancyArrowPatch, Rectangle

    r = params.diameter / 2
    zc = params.z_cg
    zp = params.mass * zc / (params.mass - canopy_mass)
    fig, ax = plt.subplots(figsize=(5.2, 6.4), constrained_layout=True)
    s = np.linspace(-np.pi / 2, np.pi / 2, 100)
    ax.plot(r * np.sin(s), -r * np.cos(s), color="C0", lw=2.5, label=f"canopy, $D_P$ = {params.diameter:g} m")
    for x in (-r, r):
        ax.plot([x, 0], [0, zp], color="0.5", lw=0.8)
    ax.add_patch(Rectangle((-0.45, zp - 0.3), 0.9, 0.6, color="C1", label="payload"))
    ax.plot(0, 0, "ko", ms=6)
    ax.annotate("O (centre of pressure)", (0, 0), (0.25, -0.35), fontsize=9)
    ax.plot(0, zc, "o", mfc="w", mec="k", ms=9)
    ax.plot(0, zc, "k+", ms=9)
    ax.annotate(f"CG, $z_{{CG}}$ = {zc:g} m", (0, zc), (0.35, zc - 0.2), fontsize=9)

    def arrow(x0, z0, dx, dz, color, text, off=(0.1, 0.1)):
        ax.add_patch(FancyArrowPatch((x0, z0), (x0 + dx, z0 + dz), arrowstyle="-|>", mutation_scale=14, color=color, lw=1.6))
        ax.annotate(text, (x0 + dx, z0 + dz), (x0 + dx + off[0], z0 + dz + off[1]), color=color, fontsize=11)

    arrow(0, 0, 2.5, 0, "k", "$x$", (0.1, 0.25))
    arrow(0, 0, 0, 2.5, "k", "$z$", (0.15, 0.1))
    ax.annotate("$y$ (into the page)", (0, 0), (-3.6, 0.7), fontsize=9)
    scale = 0.45
    u, w = equilibrium.u * scale, equilibrium.w * scale
    arrow(0, 0, u, w, "C3", r"$\vec V$", (0.1, 0.0))
    ax.plot([u, u], [0, w], color="C3", lw=0.6, ls=":")
    ax.plot([0, u], [w, w], color="C3", lw=0.6, ls=":")
    ax.annotate("$u$", (u / 2, w), (u / 2, w + 0.45), color="C3", fontsize=10)
    ax.annotate("$w$", (u, w / 2), (u + 0.15, w / 2), color="C3", fontsize=10)
    a = equilibrium.alpha
    ax.add_patch(Arc((0, 0), 3.0, 3.0, theta1=90 - np.degrees(a), theta2=90, color="C3"))
    ax.annotate(r"$\alpha$", (0, 0), (0.5 * np.sin(a / 2) * 3.4, 0.5 * np.cos(a / 2) * 3.4 + 0.2), color="C3", fontsize=11)
    # local vertical: body z is tilted by theta from it (pitch about y)
    th = equilibrium.theta
    g = np.array([-np.sin(th), np.cos(th)]) * 3.4
    ax.plot([0, g[0]], [0, g[1]], color="C2", ls="--", lw=1.0)
    ax.annotate(r"down ($\theta$ from $z$)", (g[0], g[1]), (g[0] - 2.6, g[1] + 0.3), color="C2", fontsize=9)
    ax.set_xlim(-4.2, 4.2)
    ax.set_ylim(zp + 1.0, -r - 0.8)
    ax.set_aspect("equal")
    ax.set(xlabel="x [m]", ylabel="z [m] (down the parachute axis)", title=title)
    ax.legend(loc="lower left", fontsize=8)
    return fig


def aero_curves(params, aero=None, alpha_max_deg: float = 40.0, title="Fig. 2"):
    """C_N and C_T against α (Fig. 2).

    Parameters
    ----------
    params : Parachute
        Parameters of the Eqs. (9)-(10) fit.
    aero : AeroModel, optional
        Aerodynamics to draw instead of the fit.
    alpha_max_deg : float
        Upper end of the α axis [deg].
    title : str
        Figure title.
    """
    aero = PolynomialAero.from_params(params) if aero is None else aero
    a = np.linspace(0.0, alpha_max_deg, 401)
    cn, ct = aero.coefficients(a * DEG)
    fig, ax = plt.subplots(1, 2, figsize=(7.2, 3.0), constrained_layout=True)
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
    """V, α and θ of an :func:`~parachute.analysis.equilibrium.equilibrium_sweep` (Figs. 3-5).

    Parameters
    ----------
    df : pandas.DataFrame
        The Eaton sweep.
    x : str
        Column swept.
    xlabel, title : str
        Axis label and figure title.
    ref : pandas.DataFrame, optional
        The White-Wolf sweep, drawn dashed.
    """
    fig, ax = plt.subplots(1, 3, figsize=(7.6, 2.9), constrained_layout=True)
    for a, col, lab in zip(ax, ("V", "alpha_deg", "theta_deg"), ("V [m/s]", r"$\alpha$ [deg]", r"$\theta$ [deg]")):
        a.plot(df[x], df[col], label="Eaton")
        if ref is not None:
            a.plot(ref[x], ref[col], "--", label="White-Wolf")
        a.set(xlabel=xlabel, ylabel=lab)
        a.tick_params(labelsize=9)
        a.grid(alpha=0.3)
    if ref is not None:
        ax[0].legend(fontsize=9)
    fig.suptitle(title)
    return fig


def boundary_plot(df: pd.DataFrame, x: str, xlabel: str, title: str):
    """Minimum C_Nα against density or k (Figs. 6-7).

    Parameters
    ----------
    df : pandas.DataFrame
        From :func:`~parachute.analysis.stability.boundary`.
    x : str
        Column varied (``"density"`` or ``"ai_scale"``).
    xlabel, title : str
        Axis label and figure title.
    """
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
    """One panel per column, one line per run (Figs. 8-12, 14-17).

    Parameters
    ----------
    frames : mapping
        ``{name: Trajectory.to_frame()}``.
    columns : sequence of str
        Columns to draw, one panel each.
    labels : sequence of str, optional
        Panel y labels (default the column names).
    title : str
        Figure title.
    x : str
        Column on the horizontal axis.
    xlabel : str
        Its label.
    """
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
    """θ, u and w of the Table 3 run (Figs. 18-20 in one figure).

    Parameters
    ----------
    frames : mapping
        ``{name: Trajectory.to_frame()}``.
    title : str
        Figure title.
    """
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
    title : str
        Figure title.
    """
    from ..model.dynamics import euler_to_dcm

    fig = plt.figure(figsize=(6, 5.5))
    ax = fig.add_subplot(projection="3d")
    for k, (name, df) in enumerate(frames.items()):
        sel = df[df.t >= t_from]
        pos = np.c_[sel.north, sel.east, sel.h]
        ang = np.radians(sel[["phi_deg", "theta_deg", "psi_deg"]].to_numpy())
        for i in range(0, len(sel), every):
            z = euler_to_dcm(*ang[i])[:, 2] * length  # NED components of body z
            ax.plot([pos[i, 0], pos[i, 0] + z[0]], [pos[i, 1], pos[i, 1] + z[1]],
                    [pos[i, 2], pos[i, 2] - z[2]], color=STILL_COLORS[k % len(STILL_COLORS)], lw=0.7,
                    alpha=0.8)  # fmt: skip
        ax.plot(pos[:, 0], pos[:, 1], pos[:, 2], color=STILL_COLORS[k % len(STILL_COLORS)], lw=1.2, label=name)
    ax.set(xlabel="north [m]", ylabel="east [m]", zlabel="altitude [m]", title=title)
    if len(frames) > 1:
        ax.legend(fontsize=8)
    return fig
