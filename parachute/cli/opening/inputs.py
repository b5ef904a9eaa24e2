"""``parachute open``'s inputs: the reefing schedule, the spread of ``--draws``, where each input
comes from (:func:`parachute.cli.opening.opening_inputs`), and the flags the checks name."""

from __future__ import annotations

import math

from ..common import (
    InputError, number, positive,
)

__all__ = ["opening_inputs", "parse_reef", "OpeningFailed", "MASS_EXPONENT", "SOURCES", "DEFAULT_SPREAD",
           "parse_spread", "spread_ranges"]

#: The default ranges of ``--draws``, as factors on the run's own value: stated assumptions, not
#: measured spreads (no source gives them for a preset's canopy); ``--spread`` replaces them.
DEFAULT_SPREAD = {"fill_constant": (0.5, 2.0), "drag_area": (0.9, 1.1), "speed": (0.9, 1.1),
                  "riser_stiffness": (0.5, 2.0)}


def parse_spread(text: str | None) -> dict:
    """A ``--spread NAME=LOW:HIGH,...`` value as ``{name: (low, high)}`` (absolute values).

    Parameters
    ----------
    text : str or None
        Items ``NAME=LOW:HIGH`` separated by commas; NAME one of
        :data:`parachute.studies.opening.SPREAD_INPUTS`.  None or empty: the defaults.

    Returns
    -------
    dict
        The ranges given (empty for None).

    Raises
    ------
    InputError
        Naming ``--spread`` and the item: a malformed item, an unknown input, a number that
        is not one, a range out of order.
    """
    from ...studies.opening import SPREAD_INPUTS

    out = {}
    if text is None or not text.strip():
        return out
    for item in (x.strip() for x in text.split(",")):
        name, eq, rng = item.partition("=")
        lo_text, colon, hi_text = rng.partition(":")
        if not eq or not colon:
            raise InputError(f"--spread: expected NAME=LOW:HIGH (fill_constant=5:20), got {item!r}")
        name = name.strip().replace("-", "_")
        if name not in SPREAD_INPUTS:
            raise InputError(f"--spread {item!r}: {name!r} cannot be drawn; one of {', '.join(SPREAD_INPUTS)}")
        lo, hi = number(lo_text, f"--spread {item!r} low"), number(hi_text, f"--spread {item!r} high")
        if not (lo >= 0 and hi >= lo):
            raise InputError(f"--spread {item!r}: need 0 <= LOW <= HIGH, got {lo:g}:{hi:g}")
        out[name] = (lo, hi)
    return out


def spread_ranges(given: dict, base: dict) -> tuple[dict, dict]:
    """The ranges ``--draws`` uses: those given, else :data:`DEFAULT_SPREAD` on the run's values.

    Parameters
    ----------
    given : dict
        From :func:`parse_spread`.
    base : dict
        The run's inputs (``fill_constant``, ``drag_area``, ``speed`` and, with a riser,
        ``riser_stiffness``).

    Returns
    -------
    (dict, dict)
        ``{name: (low, high)}`` and ``{name: source}`` (``"--spread"`` or the default's factors).
    """
    if given:
        return dict(given), {k: "--spread" for k in given}
    ranges, sources = {}, {}
    for name, (a, b) in DEFAULT_SPREAD.items():
        if name in base:
            ranges[name] = (a * base[name], b * base[name])
            sources[name] = f"default {a:g}-{b:g}x the run's value: an assumption, not a measured spread"
    return ranges, sources

#: k of the apparent-mass law m_a = m_a0 (CdS / CdS_0)^k used by the command (the module's default).
MASS_EXPONENT = 1.5

#: Where each input of the opening comes from, for the help and the chapter.
SOURCES = {
    "mass": "params.mass",
    "diameter": "params.diameter (D_P, projected)",
    "drag_area": "params.ct_trim x pi params.diameter^2 / 4",
    "density": "params.density, or the preset's atmosphere at --altitude",
    "gravity": "params.gravity, or the preset's gravity at --altitude; --gravity overrides",
    "flight_path_angle": "the preset's start state; --path-angle overrides",
    "full_apparent_mass": "A_33 = k pi rho K_33 D_P^3 / 6 at that density",
}


def parse_reef(text: str | None, fill_time: float, exponent: float, final_fill: float | None = None):
    """A ``--reef RATIO@TIME[:FILL],...`` schedule as a :class:`~parachute.analysis.opening.Reefing`.

    Parameters
    ----------
    text : str or None
        The flag's value: stages in time order, each the reefed drag-area ratio CdS/CdS_0 in
        (0, 1], ``@``, its disreef time after line stretch [s] and optionally ``:`` and its
        own fill time [s].  None or empty: no reefing.
    fill_time : float
        t_f, the unreefed fill time [s], which sets the default fill times.
    exponent : float
        n, the drag-area growth exponent [-].
    final_fill : float, optional
        The fill time from the last reefed stage to full open [s] (default
        (1 − r_last^(1/n)) t_f).

    Returns
    -------
    Reefing or None

    Raises
    ------
    InputError
        Naming ``--reef``, the stage (counted from 1) and what is wrong: a malformed item,
        a ratio outside (0, 1], stages out of time order or with ratios not increasing, a
        fill that does not end by its disreef time.
    """
    from ...analysis.opening import ReefStage, Reefing

    if text is None or not text.strip():
        return None
    items = [s.strip() for s in text.split(",")]
    stages, r_prev = [], 0.0
    for i, item in enumerate(items, start=1):
        if "@" not in item:
            raise InputError(f"--reef stage {i}: expected RATIO@TIME[:FILL] (0.1@2.5), got {item!r}")
        ratio_text, rest = (s.strip() for s in item.split("@", 1))
        time_text, _, fill_text = (s.strip() for s in rest.partition(":"))
        ratio = number(ratio_text, f"--reef stage {i} ratio")
        if not 0.0 < ratio <= 1.0:
            raise InputError(f"--reef stage {i} ({item!r}): the ratio CdS/CdS_0 must be in (0, 1], got {ratio_text!r}")
        disreef = positive(time_text, f"--reef stage {i} ({item!r}) disreef time [s]")
        if fill_text:
            fill = positive(fill_text, f"--reef stage {i} ({item!r}) fill time [s]")
        else:
            # the power law's share of t_f between the two ratios (a ratio below the one before
            # is refused by Reefing below; here the share is kept positive so that message wins)
            fill = max(ratio ** (1.0 / exponent) - r_prev ** (1.0 / exponent), 1e-9) * fill_time
        try:
            stages.append(ReefStage(ratio, fill, disreef))
        except ValueError as exc:
            raise InputError(f"--reef stage {i} ({item!r}): {exc}") from None
        r_prev = ratio
    final = (1.0 - r_prev ** (1.0 / exponent)) * fill_time if final_fill is None else final_fill
    final = max(final, 1e-9 * fill_time)  # a last stage at ratio 1 leaves nothing to fill
    try:
        return Reefing(tuple(stages), final)
    except ValueError as exc:
        msg = str(exc)
        for j in range(len(stages)):  # Reefing counts stages from 0; the flag counts from 1
            msg = msg.replace(f"stages[{j}]", f"stage {j + 1} ({items[j]!r})")
        raise InputError(f"--reef: {msg}") from None


def path_angle(preset, params) -> float:
    """γ of the preset's start, below the horizontal [rad], the system flown as one rigid body."""
    import numpy as np

    from ...model.dynamics import IDX, euler_to_dcm
    from ...systems.registry import model_class

    rigid = params.rigid()
    x = model_class(rigid)(rigid).initial_state(preset.initial)
    v = euler_to_dcm(x[IDX["phi"]], x[IDX["theta"]], x[IDX["psi"]]) @ x[:3]
    speed = float(np.linalg.norm(v))
    return math.asin(max(-1.0, min(1.0, v[2] / speed))) if speed > 0 else math.pi / 2


def opening_inputs(preset, params=None, *, altitude=None, gravity=None, path_angle_deg=None,
                   apparent_mass: bool = True) -> dict:
    """The opening's physical inputs from a preset (module docstring: which field gives which).

    Parameters
    ----------
    preset : Preset or str
        The case (its parameters, atmosphere and start state).
    params : Parachute, optional
        Its parameters with ``--params``/``--set`` applied (default the preset's own).
    altitude : float, optional
        h [m] for the density and gravity of the preset's atmosphere (default: ``params.density``
        and ``params.gravity``).
    gravity : float, optional
        g [m/s²], >= 0, overriding the preset's (0: no gravity).
    path_angle_deg : float, optional
        γ below the horizontal [deg], in [−90, 90], overriding the preset's start.
    apparent_mass : bool, optional
        Whether m_a0 = A_33 (True, the default) or 0.

    Returns
    -------
    dict
        ``mass`` [kg], ``diameter`` [m], ``drag_area`` [m²], ``density`` [kg/m³], ``altitude``
        [m] or None, ``gravity`` [m/s²], ``gravity_from`` (``"--gravity"`` or None: the preset's),
        ``flight_path_angle_deg`` [deg], ``path_angle_from`` (words), ``apparent_mass`` (bool), ``full_apparent_mass`` [kg] (0 when off) and
        ``axial_apparent_mass`` [kg] (A_33 either way).

    Raises
    ------
    InputError
        Naming ``--preset``, ``--altitude``, ``--gravity`` or ``--path-angle`` for a value out
        of range.
    """
    from ...model.inertia import apparent_terms
    from ...systems.presets import as_preset

    try:
        preset = as_preset(preset)
    except ValueError as exc:
        raise InputError(f"--preset: {exc}") from None
    rigid = (preset.params if params is None else params).rigid()
    if altitude is None:
        rho, g = rigid.density, rigid.gravity
    else:
        if not math.isfinite(altitude):
            raise InputError(f"--altitude must be finite [m], got {altitude!r}")
        try:
            rho, g = preset.environment(rigid).at(altitude)
        except ValueError as exc:
            raise InputError(f"--altitude {altitude:g}: {exc}") from None
        if not (math.isfinite(rho) and rho > 0 and math.isfinite(g)):
            raise InputError(f"--altitude {altitude:g}: the atmosphere gives a density of {rho!r} kg/m^3 there")
    gravity_from = None
    if gravity is not None:
        if not (math.isfinite(gravity) and gravity >= 0):
            raise InputError(f"--gravity must be >= 0 [m/s^2] (or off), got {gravity!r}")
        g, gravity_from = gravity, "--gravity"
    if path_angle_deg is None:
        gamma = path_angle(preset, rigid)
        angle_from = f"the preset's {'glide' if preset.initial.get('equilibrium') else 'start'}"
    else:
        if not (math.isfinite(path_angle_deg) and abs(path_angle_deg) <= 90.0):
            raise InputError(f"--path-angle must be in [-90, 90] deg below the horizontal, got {path_angle_deg!r}")
        gamma, angle_from = math.radians(path_angle_deg), "--path-angle"
    a33 = apparent_terms(rigid, rho).a33
    return {
        "mass": rigid.mass, "diameter": rigid.diameter, "drag_area": rigid.ct_trim * rigid.area,
        "density": float(rho), "altitude": altitude, "gravity": float(g), "gravity_from": gravity_from,
        "flight_path_angle_deg": math.degrees(gamma), "path_angle_from": angle_from,
        "apparent_mass": bool(apparent_mass), "full_apparent_mass": a33 if apparent_mass else 0.0,
        "axial_apparent_mass": a33,
    }  # fmt: skip


class OpeningFailed(RuntimeError):
    """The integration of an opening failed (exit status 4, as every failed integration)."""

    #: The exit status and the words before the message.
    exit_status, exit_words = 4, "integration failed"


#: Which flag a field named in a library message comes from.
FLAGS = {
    "exponent": "--exponent", "line_stretch_speed": "--speed", "density": "--altitude or --set density",
    "gravity": "--gravity", "flight_path_angle": "--path-angle", "duration": "--duration",
    "mass": "--set mass", "drag_area": "--set ct_trim or diameter", "full_apparent_mass": "--set k33",
    "fill_constant": "--fill-constant", "diameter": "--set diameter", "stiffness": "--riser-stiffness",
    "damping_ratio": "--riser-damping-ratio", "canopy_mass": "--canopy-mass", "output_step": "--output-step",
    "payload_mass": "--set mass or --canopy-mass",
}  # fmt: skip


def flagged(exc: ValueError) -> InputError:
    """A library ValueError with the flag of the field it names."""
    field = str(exc).split(" ", 1)[0]
    flag = FLAGS.get(field)
    return InputError(f"{flag}: {exc}" if flag else str(exc))
