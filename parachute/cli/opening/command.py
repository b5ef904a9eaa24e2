"""``parachute open`` itself: the opening of a preset (:func:`parachute.cli.opening.preset_opening`), the command and
its parser."""

from __future__ import annotations

import math

from ..common import (
    RESULT_LIMIT, InputError, check_outputs, check_results, check_suffix, emit, fmt, number, positive,
    resolve_params, what_was_run,
)
from .inputs import (
    MASS_EXPONENT, SOURCES, OpeningFailed, flagged, opening_inputs, parse_reef, parse_spread,
    spread_ranges,
)  # fmt: skip

__all__ = ["register", "cmd_open", "preset_opening"]


def preset_opening(preset, line_stretch_speed: float, fill_constant: float, *, params=None, exponent: float = 1.0,
                   apparent_mass: bool = True, altitude=None, gravity=None, path_angle_deg=None, reef=None,
                   final_fill=None, duration=None, rtol: float = 1e-8, riser_stiffness=None,
                   riser_damping_ratio=None, canopy_mass=None, output_step=None):
    """The opening of a preset's canopy from line stretch: what ``parachute open`` computes.

    Parameters
    ----------
    preset : Preset or str
        The case; its fields give m, D_0, CdS_0, ρ, g, γ and m_a0 (:func:`opening_inputs`).
    line_stretch_speed : float
        V_s [m/s], > 0.
    fill_constant : float
        n_fill of t_f = n_fill D_0 / V_s [-], > 0 (the canopy's own: no default is given).
    params : Parachute, optional
        The preset's parameters changed (default its own).
    exponent : float, optional
        n of CdS = CdS_0 (t/t_f)^n [-] (default 1).
    apparent_mass : bool, optional
        Include the growing axial apparent mass (default True).
    altitude, gravity, path_angle_deg : float, optional
        As :func:`opening_inputs`.
    reef : str or Reefing, optional
        Reefed stages: a ``--reef`` text (:func:`parse_reef`) or a Reefing.
    final_fill : float, optional
        The last fill of a reefed opening [s] (:func:`parse_reef`'s default otherwise).
    duration : float, optional
        End of the run [s], at or after full open (default 1.5 times the end of the last fill).
    rtol : float, optional
        The integration's relative tolerance (default 1e-8).
    riser_stiffness : float, optional
        k = EA / L of an elastic riser [N/m] (:mod:`parachute.analysis.opening.riser`); None
        (default) for the rigid riser.
    riser_damping_ratio : float, optional
        ζ of the elastic riser [-], >= 0 (default 0).
    canopy_mass : float, optional
        m_c [kg], in (0, m): the part of ``params.mass`` that is the canopy (the payload is the
        rest); required with ``riser_stiffness`` (a preset holds only the system's mass).
    output_step : float, optional
        The elastic run's output step [s] (default a sixteenth of the riser's period; refused
        above an eighth).

    Returns
    -------
    (dict, OpeningLoad or ElasticOpening)
        What ``--json`` prints (``inputs``, ``sources``, ``peak_force`` [N], ``peak_time`` [s],
        ``load_factor`` [-], ``ballistic_mass_ratio`` [-], ``pflanz_x1`` [-], ``stages``, and
        with a riser ``riser``: its stiffness, period and the snatch factor over the rigid
        riser) and the run itself (the elastic one when a riser is given).

    Raises
    ------
    InputError
        For an input out of range, naming its flag.
    OpeningFailed
        When the integration fails.

    Examples
    --------
    >>> d, run = preset_opening("baseline", 50.0, 10.0, apparent_mass=False, gravity=0.0)
    >>> bool(abs(d["load_factor"] / d["pflanz_x1"] - 1) < 1e-6)
    True
    """
    from ...analysis.opening import Inflation, Reefing, Riser, elastic_opening, opening_load, pflanz_x1

    inp = opening_inputs(preset, params, altitude=altitude, gravity=gravity, path_angle_deg=path_angle_deg,
                         apparent_mass=apparent_mass)  # fmt: skip
    speed, n_fill, n = float(line_stretch_speed), float(fill_constant), float(exponent)
    for flag, v in (("--speed", speed), ("--fill-constant", n_fill), ("--exponent", n)):
        if not (math.isfinite(v) and v > 0):
            raise InputError(f"{flag} must be a positive number, got {v!r}")
    q0 = 0.5 * inp["density"] * speed * speed * inp["drag_area"]  # products: inf, never an OverflowError
    if not (math.isfinite(q0) and q0 <= RESULT_LIMIT):
        raise InputError(f"--speed {speed:g}: the full drag at line stretch, ½ρV_s²CdS_0 = {q0:.3g} N, is past "
                         f"any physical range (|x| > {RESULT_LIMIT:g})")  # fmt: skip
    try:
        infl = Inflation.from_fill_constant(inp["drag_area"], n_fill, inp["diameter"], speed, exponent=n,
                                            full_apparent_mass=inp["full_apparent_mass"],
                                            mass_exponent=MASS_EXPONENT)  # fmt: skip
    except ValueError as exc:
        raise flagged(exc) from None
    if final_fill is not None and not reef:
        raise InputError(f"--final-fill {final_fill:g}: it is the last fill of a reefed opening; give --reef")
    reefing = reef if isinstance(reef, Reefing) else parse_reef(reef, infl.fill_time, n, final_fill)
    last = reefing.transitions(infl.fill_time)[-1] if reefing is not None else None
    fill_end = infl.fill_time if last is None else last.start + last.fill
    if duration is None:
        duration = 1.5 * fill_end  # the fill and the fall of the load after it
    elif not duration >= fill_end:
        raise InputError(f"--duration {duration:g}: the run must reach full open, at {fmt(fill_end)} s")
    riser = None
    if riser_stiffness is None:
        for flag, v in (("--riser-damping-ratio", riser_damping_ratio), ("--canopy-mass", canopy_mass),
                        ("--output-step", output_step)):
            if v is not None:
                raise InputError(f"{flag} {v:g}: it belongs to the elastic riser; give --riser-stiffness")
    else:
        if canopy_mass is None:
            raise InputError("--canopy-mass: the elastic riser needs the canopy's own mass [kg] (the preset "
                             "holds only the system's, params.mass); give --canopy-mass")
        if not (math.isfinite(canopy_mass) and 0.0 < canopy_mass < inp["mass"]):
            raise InputError(f"--canopy-mass must be in (0, {inp['mass']:g}) kg, the part of params.mass "
                             f"that is the canopy, got {canopy_mass!r}")
        try:
            riser = Riser(riser_stiffness, canopy_mass, 0.0 if riser_damping_ratio is None else riser_damping_ratio)
        except ValueError as exc:
            raise flagged(exc) from None
    gamma = math.radians(inp["flight_path_angle_deg"])
    try:
        elastic = None
        if riser is not None:  # first: its checks (the riser's period against the step) before any work
            elastic = elastic_opening(inp["mass"] - riser.canopy_mass, speed, infl, inp["density"], riser,
                                      gravity=inp["gravity"], flight_path_angle=gamma,
                                      apparent_mass=bool(apparent_mass), reefing=reefing, duration=duration,
                                      output_step=output_step, rtol=rtol)  # fmt: skip
        run = opening_load(inp["mass"], speed, infl, inp["density"], gravity=inp["gravity"],
                           flight_path_angle=gamma, apparent_mass=bool(apparent_mass), reefing=reefing,
                           duration=duration, rtol=rtol)  # fmt: skip
    except ValueError as exc:
        raise flagged(exc) from None
    except RuntimeError as exc:  # the solver gave up: a fill too short for the arithmetic, say
        raise OpeningFailed(f"{exc}; check --speed {speed:g}, --fill-constant {n_fill:g}, "
                            f"--exponent {n:g}" + (f", --reef {reef}" if isinstance(reef, str) else "")) from None
    rigid = run
    riser_data = None
    if elastic is not None:
        share = elastic.payload_mass / inp["mass"]  # the rigid riser's pull on the payload alone
        riser_data = {"stiffness": riser.stiffness, "damping_ratio": riser.damping_ratio,
                      "canopy_mass": riser.canopy_mass, "payload_mass": elastic.payload_mass,
                      "damping": elastic.damping, "period": elastic.period, "output_step": elastic.output_step,
                      "rigid_peak_force": share * rigid.peak_force, "rigid_peak_time": rigid.peak_time,
                      "snatch_factor": elastic.peak_force / (share * rigid.peak_force)}  # fmt: skip
        run = elastic
    stages = [{"stage": s.stage + 1, "reefed": s.reefing_index is not None, "ratio": s.ratio, "start": s.start,
               "end": s.end, "peak_force": s.peak_force, "peak_time": s.peak_time,
               "load_factor": s.peak_force / q0} for s in run.stage_peaks]  # fmt: skip
    schedule = None
    if reefing is not None:
        schedule = {"stages": [{"ratio": s.ratio, "disreef_time": s.disreef_time, "fill_time": s.fill_time,
                                "skipped": s.skipped} for s in reefing.stages],
                    "final_fill_time": reefing.final_fill_time}  # fmt: skip
    inputs = {"line_stretch_speed": speed, "fill_constant": n_fill, "exponent": n, **inp,
              "mass_exponent": MASS_EXPONENT, "fill_time": infl.fill_time, "duration": duration,
              "reefing": schedule}  # fmt: skip
    data = {
        "inputs": inputs,
        "sources": dict(SOURCES),
        "dynamic_pressure": 0.5 * inp["density"] * speed**2,
        "peak_force": run.peak_force,
        "peak_time": run.peak_time,
        "load_factor": run.load_factor,
        "ballistic_mass_ratio": rigid.ballistic_mass_ratio,
        "pflanz_x1": pflanz_x1(rigid.ballistic_mass_ratio, n),
        "peak_at_end": bool(run.peak_time >= run.time[-1] - 1e-9 * max(run.time[-1], 1.0)),
        "stages": stages,
        "riser": riser_data,
    }  # fmt: skip
    return data, run


def _optional(text, flag, parse=number):
    return None if text is None else parse(text, flag)


def cmd_open(args) -> int:
    """``parachute open``: the opening load of the preset's canopy from line stretch.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed arguments.

    Returns
    -------
    int
        The exit status.
    """
    from ...systems.presets import get_preset

    try:
        preset = get_preset(args.preset)
    except ValueError as exc:
        raise InputError(f"--preset: {exc}") from None
    params, _ = resolve_params(args)
    speed = positive(args.speed, "--speed")
    n_fill = positive(args.fill_constant, "--fill-constant")
    n = positive(args.exponent, "--exponent")
    final_fill = _optional(args.final_fill, "--final-fill", positive)
    duration = _optional(args.duration, "--duration", positive)
    altitude = _optional(args.altitude, "--altitude")
    path_angle = _optional(args.path_angle, "--path-angle")
    off = args.gravity is not None and args.gravity.strip().lower() == "off"
    gravity = 0.0 if off else _optional(args.gravity, "--gravity")
    stiffness = _optional(args.riser_stiffness, "--riser-stiffness", positive)
    zeta = _optional(args.riser_damping_ratio, "--riser-damping-ratio")
    if zeta is not None and not zeta >= 0:
        raise InputError(f"--riser-damping-ratio must be >= 0, got {args.riser_damping_ratio!r}")
    canopy = _optional(args.canopy_mass, "--canopy-mass", positive)
    step = _optional(args.output_step, "--output-step", positive)
    draws = None if args.draws is None else int(positive(args.draws, "--draws"))
    if args.draws is not None and (draws != float(args.draws) or draws > 100_000):
        raise InputError(f"--draws must be a whole number from 1 to 100000, got {args.draws!r}")
    seed = 0 if args.seed is None else number(args.seed, "--seed")
    if not (seed >= 0 and seed == int(seed)):
        raise InputError(f"--seed must be a whole number >= 0, got {args.seed!r}")
    if draws is None and (args.seed is not None or args.spread is not None):
        raise InputError(f"{'--seed' if args.seed is not None else '--spread'}: it belongs to --draws; give --draws N")
    spread = parse_spread(args.spread)
    if "riser_stiffness" in spread and stiffness is None or "riser_damping_ratio" in spread and stiffness is None:
        raise InputError("--spread: a riser's input can be drawn only with --riser-stiffness")
    check_suffix(args.plot, (".png",))
    check_suffix(args.out, (".csv", ".parquet"))
    check_outputs(plot=args.plot, out=args.out)  # before any work: nothing is written on a bad input
    data, run = preset_opening(preset, speed, n_fill, params=params, exponent=n,
                               apparent_mass=args.apparent_mass == "on", altitude=altitude, gravity=gravity,
                               path_angle_deg=path_angle, reef=args.reef, final_fill=final_fill,
                               duration=duration, riser_stiffness=stiffness, riser_damping_ratio=zeta,
                               canopy_mass=canopy, output_step=step)  # fmt: skip
    data = {"preset": args.preset, **data}
    if draws is not None:
        data["distribution"] = _distribution(data, draws, int(seed), spread)
    check_results(args, data, {"--speed": args.speed, "--fill-constant": args.fill_constant})
    fig = None
    if args.plot:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        from ...plots.opening import load_plot

        fig = load_plot(run, title=f"{args.preset}: V_s = {speed:g} m/s, n_fill = {n_fill:g}, n = {n:g}")
    from ...io.files import atomic_paths, write_frame

    with atomic_paths([args.plot, args.out]) as (plot_tmp, out_tmp):  # all outputs or none
        if plot_tmp is not None:
            fig.savefig(plot_tmp, format="png", dpi=150)
        if out_tmp is not None:
            import pandas as pd

            if data["riser"] is None:
                frame = pd.DataFrame({"t": run.time, "V": run.speed, "F": run.force, "CdS": run.drag_area,
                                      "m_a": run.apparent_mass})  # fmt: skip
            else:
                frame = pd.DataFrame({"t": run.time, "V": run.payload_speed, "V_c": run.canopy_speed,
                                      "e": run.extension, "F": run.force, "CdS": run.drag_area,
                                      "m_a": run.apparent_mass})  # fmt: skip
            write_frame(frame, out_tmp, "." + args.out.rsplit(".", 1)[-1].lower())
    if fig is not None:
        plt.close(fig)
    emit(args, data, _text(args, data))
    return 0


def _distribution(data: dict, draws: int, seed: int, spread: dict) -> dict:
    """The peak load over ``draws`` seeded draws of the uncertain inputs, with a bar on a terminal."""
    from ...studies.opening import peak_load_distribution
    from ..common import ProgressBar

    i, r = data["inputs"], data["riser"]
    base = {"mass": i["mass"], "drag_area": i["drag_area"], "diameter": i["diameter"], "speed": i["line_stretch_speed"],
            "density": i["density"], "fill_constant": i["fill_constant"], "gravity": i["gravity"],
            "flight_path_angle": math.radians(i["flight_path_angle_deg"]), "exponent": i["exponent"],
            "full_apparent_mass": i["full_apparent_mass"]}  # fmt: skip
    if r is not None:
        base.update(riser_stiffness=r["stiffness"], canopy_mass=r["canopy_mass"], riser_damping_ratio=r["damping_ratio"])
    ranges, sources = spread_ranges(spread, base)
    try:
        with ProgressBar("opening draws", "run") as bar:
            dist = peak_load_distribution(base, ranges, draws, seed, progress=bar)
    except ValueError as exc:
        raise InputError(f"--spread: {exc}") from None
    except RuntimeError as exc:
        raise OpeningFailed(f"a draw: {exc}") from None
    return {"draws": draws, "seed": seed, "ranges": {k: list(v) for k, v in ranges.items()}, "sources": sources,
            "percentiles": dist.percentiles, "nominal_peak_force": data["peak_force"],
            "peak_time_median": float(dist.samples["peak_time"].median())}  # fmt: skip


def _text(args, d: dict) -> str:
    """The summary for people: what was run, the inputs and their sources, the peak, the stages."""
    i = d["inputs"]
    how = (f"n_fill = {i['fill_constant']:g}, n = {i['exponent']:g}, "
           + ("" if d["riser"] is None else f"elastic riser k = {d['riser']['stiffness']:g} N/m, ")
           + "apparent mass "
           f"{'on' if i['apparent_mass'] else 'off'}, "
           + (f"{len(i['reefing']['stages'])} reefed stage{'s' if len(i['reefing']['stages']) > 1 else ''}"
              if i["reefing"] else "unreefed"))  # fmt: skip
    rho_from = "params.density" if i["altitude"] is None else f"atmosphere at {fmt(i['altitude'])} m"
    g_from = ("params.gravity" if i["altitude"] is None else "at that altitude") if i["gravity_from"] is None \
        else i["gravity_from"]
    ma_off = "" if i["apparent_mass"] else ", off"
    rows = [
        ("m, mass (params.mass)", fmt(i["mass"]), "kg"),
        ("D_0, diameter (params.diameter, D_P)", fmt(i["diameter"]), "m"),
        ("CdS_0 = C_T,trim π D_P²/4", fmt(i["drag_area"]), "m^2"),
        (f"ρ, density ({rho_from})", fmt(i["density"]), "kg/m^3"),
        (f"g, gravity ({g_from})", fmt(i["gravity"]), "m/s^2"),
        (f"γ, path below the horizontal ({i['path_angle_from']})", fmt(i["flight_path_angle_deg"]), "deg"),
        (f"m_a0, axial apparent mass (A_33{ma_off})", fmt(i["axial_apparent_mass"]), "kg"),
        ("V_s, speed at line stretch", fmt(i["line_stretch_speed"]), "m/s"),
        ("t_f = n_fill D_0 / V_s, fill time", fmt(i["fill_time"]), "s"),
        ("A, ballistic mass ratio", fmt(d["ballistic_mass_ratio"]), "-"),
        ("peak riser load F_max", fmt(d["peak_force"]), "N"),
        ("time of the peak after line stretch", fmt(d["peak_time"]), "s"),
        ("X = F_max / (½ρV_s² CdS_0), load factor", fmt(d["load_factor"]), "-"),
        ("Pflanz's X_1(A, n), no m_a, no g", fmt(d["pflanz_x1"]), "-"),
    ]  # fmt: skip
    r = d["riser"]
    if r is not None:
        rows[10:10] = [
            ("k, riser stiffness EA/L", fmt(r["stiffness"]), "N/m"),
            ("ζ, riser damping ratio", fmt(r["damping_ratio"]), "-"),
            ("m_c, canopy mass (the payload: the rest)", fmt(r["canopy_mass"]), "kg"),
            ("riser period at line stretch", fmt(r["period"]), "s"),
            ("rigid riser's peak on the payload", fmt(r["rigid_peak_force"]), "N"),
        ]
        rows.append(("snatch factor T_max / rigid peak", fmt(r["snatch_factor"]), "-"))
    width = max(len(r[0]) for r in rows)
    lines = [what_was_run(args, "opening load", how)]
    lines += [f"  {label:<{width}}  {value:>9} {unit}" for label, value, unit in rows]
    if d["inputs"]["reefing"]:
        lines += ["", "  stage  CdS/CdS_0   from [s]     to [s]   peak [N]    at [s]   X [-]"]
        for s in d["stages"]:
            lines.append(f"  {s['stage']:>5}  {fmt(s['ratio']):>9}  {fmt(s['start']):>9}  {fmt(s['end']):>9}"
                         f"  {fmt(s['peak_force']):>9}  {fmt(s['peak_time']):>8}"
                         f"  {fmt(s['load_factor']):>6}")  # fmt: skip
    if d["peak_at_end"]:
        lines.append("note: the load still rises at the end of the run (V_s is below the terminal speed), "
                     "so this is no opening peak")  # fmt: skip
    dist = d.get("distribution")
    if dist is not None:
        lines += ["", f"  peak riser load over {dist['draws']} draws (seed {dist['seed']}), each input uniform in:"]
        for name, (lo, hi) in dist["ranges"].items():
            lines.append(f"    {name:<20} {fmt(lo):>9} to {fmt(hi):<9} ({dist['sources'][name]})")
        pct = dist["percentiles"]
        for key, label in (("p5", "5th percentile"), ("p50", "median"), ("p95", "95th percentile"),
                           ("p99", "99th percentile"), ("max", "largest")):
            lines.append(f"    {label:<20} {fmt(pct[key]):>9} N")
    lines.append(f"verdict: the riser pulls at most {fmt(d['peak_force'])} N, X = {fmt(d['load_factor'])}, "
                 f"{fmt(d['peak_time'])} s after line stretch"
                 + ("" if dist is None else f"; {fmt(dist['percentiles']['p99'])} N at the 99th percentile of "
                    f"{dist['draws']} draws"))  # fmt: skip
    outs = [o for o in (args.plot, args.out) if o]
    if outs:
        lines.append("wrote " + " and ".join(outs))
    return "\n".join(lines)


def register(sub, add_common) -> None:
    """Add ``open`` to the CLI.

    Parameters
    ----------
    sub : argparse._SubParsersAction
        From ``add_subparsers``.
    add_common : callable
        Adds the shared options (:func:`parachute.cli.common.add_common`).
    """
    sp = sub.add_parser(
        "open", help="opening load from line stretch (axial model with a growing apparent mass, reefing)",
        description="The axial opening load of the preset's canopy (parachute.analysis.opening, Eqs. 1-2). "
        "Inputs: m = params.mass; D_0 = params.diameter (the projected D_P); CdS_0 = params.ct_trim x "
        "pi D_P^2/4 (at trim C_N = 0: the whole force is axial); rho, g = params.density, params.gravity, "
        "or the preset's atmosphere and gravity at --altitude; the path angle of the preset's start; the "
        "full apparent mass m_a0 = A_33 = k pi rho K_33 D_P^3/6 (axial), grown as m_a0 (CdS/CdS_0)^1.5. "
        "A subsonic, incompressible model with a rigid riser, or with --riser-stiffness an elastic one "
        "(parachute.analysis.opening.riser: payload and canopy as two masses joined by a tension-only "
        "spring-damper, which gives the snatch load and its ringing).",
    )  # fmt: skip
    add_common(sp)
    sp.add_argument("--speed", required=True, metavar="V_s", help="speed along the path at line stretch [m/s], > 0")
    sp.add_argument("--fill-constant", required=True, metavar="N",
                    help="n_fill of t_f = n_fill D_0 / V_s [-], > 0; no default: the canopy's own value "
                         "(no table of fill constants is included)")  # fmt: skip
    sp.add_argument("--exponent", default="1", metavar="n",
                    help="n of CdS = CdS_0 (t/t_f)^n [-] (default 1, linear growth; >= 2/3 with the apparent "
                         "mass on, >= 1 reefed)")  # fmt: skip
    sp.add_argument("--altitude", default=None, metavar="H",
                    help="altitude [m] for the density and gravity of the preset's atmosphere (default: "
                         "params.density and params.gravity; the baseline's atmosphere is uniform)")  # fmt: skip
    sp.add_argument("--apparent-mass", default="on", choices=("on", "off"),
                    help="include the growing axial apparent mass A_33 (default on)")
    sp.add_argument("--reef", default=None, metavar="RATIO@TIME[:FILL],...",
                    help="reefed stages in time order: drag-area ratio in (0, 1], disreef time after line stretch "
                         "[s], optional fill time [s] (default: the power law's share of t_f)")  # fmt: skip
    sp.add_argument("--final-fill", default=None, metavar="SECONDS",
                    help="fill time from the last reefed stage to full open [s] (default (1 - r^(1/n)) t_f)")
    sp.add_argument("--gravity", default=None, metavar="G|off",
                    help="g [m/s^2] along the path, or off (default: the preset's, see --altitude)")
    sp.add_argument("--path-angle", default=None, metavar="DEG",
                    help="flight-path angle below the horizontal [deg] (default: the preset's start)")
    sp.add_argument("--duration", default=None, metavar="SECONDS",
                    help="end of the run [s] (default 1.5 times the end of the last fill)")
    sp.add_argument("--riser-stiffness", default=None, metavar="N/m",
                    help="an elastic riser of stiffness k = EA/L [N/m] between the payload and the canopy "
                         "(default: a rigid riser); needs --canopy-mass")  # fmt: skip
    sp.add_argument("--riser-damping-ratio", default=None, metavar="ZETA",
                    help="the elastic riser's damping ratio [-], of critical for the open system (default 0)")
    sp.add_argument("--canopy-mass", default=None, metavar="KG",
                    help="the canopy's own mass [kg], part of params.mass (the payload is the rest); "
                         "required with --riser-stiffness")  # fmt: skip
    sp.add_argument("--output-step", default=None, metavar="SECONDS",
                    help="the elastic run's output step [s] (default: a sixteenth of the riser's period; "
                         "a riser whose period is under 8 steps is refused)")  # fmt: skip
    sp.add_argument("--draws", default=None, metavar="N",
                    help="a seeded Monte Carlo of N openings over the uncertain inputs: percentiles of the peak "
                         "load (the number that sizes a riser)")  # fmt: skip
    sp.add_argument("--seed", default=None, metavar="S", help="the draws' seed (default 0): the same seed, the same draws")
    sp.add_argument("--spread", default=None, metavar="NAME=LOW:HIGH,...",
                    help="the drawn inputs and their uniform ranges (fill_constant, drag_area, speed, density, mass, "
                         "exponent, riser_stiffness, riser_damping_ratio); default: fill_constant and riser_stiffness "
                         "0.5-2x, drag_area and speed 0.9-1.1x the run's values, stated assumptions")  # fmt: skip
    sp.add_argument("--plot", default=None, metavar="FILE.png", help="write the load against time")
    sp.add_argument("--out", default=None, metavar="FILE.csv|FILE.parquet",
                    help="write the time history: t [s], V [m/s], F [N], CdS [m^2], m_a [kg] (with a "
                         "riser also the canopy's V_c [m/s] and the stretch e [m])")
    sp.set_defaults(func=cmd_open)
