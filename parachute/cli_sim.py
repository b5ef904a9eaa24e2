"""Command-line subcommands that fly trajectories: ``simulate`` and ``view``."""

from __future__ import annotations

import sys

from .cli_common import InputError, ProgressBar, emit, number, positive, resolve_params

__all__ = ["register"]


def _parse_disturb(items) -> dict[str, float]:
    from .simulate import DISTURBANCES

    out: dict[str, float] = {}
    for item in items or []:
        for part in item.split(","):
            part = part.strip()
            if not part:
                continue
            if "=" not in part:
                raise InputError(f"--disturb expects NAME=VALUE, got {part!r}")
            name, value = (s.strip() for s in part.split("=", 1))
            if name not in DISTURBANCES:
                raise InputError(
                    f"--disturb: unknown name {name!r}; known: {', '.join(DISTURBANCES)}"
                )
            out[name] = out.get(name, 0.0) + number(value, f"--disturb {name}")
    return out


def cmd_simulate(args) -> int:
    from .io import write_trajectory
    from .simulate import run_preset

    params, _ = resolve_params(args)
    disturb = _parse_disturb(args.disturb)
    duration = positive(args.duration, "--duration")
    dt = positive(args.dt, "--dt")
    if dt > duration:
        raise InputError(f"--dt ({dt}) must not exceed --duration ({duration})")
    for opt, allowed in ((args.out, (".csv", ".parquet")), (args.rrd, (".rrd",))):
        if opt is not None and not opt.lower().endswith(allowed):
            raise InputError(f"output file {opt!r}: suffix must be one of {', '.join(allowed)}")
    with ProgressBar(args.preset, "s") as bar:
        traj = run_preset(args.preset, params=params, disturb=disturb, duration=duration, dt=dt,
                          progress=bar)  # fmt: skip
    if args.out:
        write_trajectory(traj, args.out)
    if args.rrd or args.spawn:
        from .viewer import log_trajectories

        from .presets import get_preset

        log_trajectories([traj], path=args.rrd, spawn=args.spawn,
                         shape=get_preset(args.preset).canopy_shape)  # fmt: skip
    summary = traj.summary()
    import pandas as pd

    emit(args, summary, pd.Series(summary).to_string())
    return 0


def cmd_view(args) -> int:
    from .io import read_trajectory
    from .viewer import log_frames

    try:
        df = read_trajectory(args.file)
    except FileNotFoundError:
        raise InputError(f"trajectory file {args.file!r} does not exist") from None
    out = args.rrd or str(args.file).rsplit(".", 1)[0] + ".rrd"
    if not out.lower().endswith(".rrd"):
        raise InputError(f"--rrd {out!r}: suffix must be .rrd")
    log_frames({args.label or "trajectory": df}, path=out, spawn=args.spawn)
    print(out, file=sys.stdout)
    return 0


def register(sub, add_common) -> None:
    """Add ``simulate`` and ``view`` to the subcommand parser.

    Parameters
    ----------
    sub : argparse._SubParsersAction
        From ``add_subparsers``.
    add_common : callable
        Adds the shared options (:func:`parachute.cli_common.add_common`).
    """
    sp = sub.add_parser("simulate", help="nonlinear 6-DoF run from the preset's initial state")
    add_common(sp)
    sp.add_argument("--disturb", action="append", default=[], metavar="NAME=VALUE,...",
                    help="add to the initial state: u,v,w [m/s], p,q,r [rad/s], phi_deg,theta_deg,psi_deg")
    sp.add_argument("--duration", default="60", help="longest run [s] (default 60)")
    sp.add_argument("--dt", default="0.05", help="output interval [s] (default 0.05)")
    sp.add_argument("--out", default=None, metavar="FILE.csv|FILE.parquet")
    sp.add_argument("--rrd", default=None, metavar="FILE.rrd", help="write a rerun recording")
    sp.add_argument("--spawn", action="store_true", help="open the rerun viewer")
    sp.set_defaults(func=cmd_simulate)

    sp = sub.add_parser("view", help="turn a saved trajectory into a rerun recording")
    sp.add_argument("file", metavar="FILE.csv|FILE.parquet")
    sp.add_argument("--rrd", default=None, metavar="FILE.rrd", help="output (default FILE.rrd)")
    sp.add_argument("--label", default=None)
    sp.add_argument("--spawn", action="store_true")
    sp.set_defaults(func=cmd_view)
