"""The ``parachute montecarlo`` subcommand (an edge over :mod:`parachute.ensemble`)."""

from __future__ import annotations

from .cli_common import InputError, ProgressBar, emit, positive, resolve_params

__all__ = ["register", "cmd_montecarlo"]


def cmd_montecarlo(args) -> int:
    """``parachute montecarlo``: draw, fly, and print percentiles.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed arguments.

    Returns
    -------
    int
        The exit status.
    """
    from .ensemble import VaryError, draw, parse_vary, percentiles, run
    from .io import atomic_path
    from .presets import get_preset

    params, _ = resolve_params(args)
    try:
        n = int(args.n)
    except ValueError:
        raise InputError(f"--n: {args.n!r} is not an integer") from None
    if n <= 0:
        raise InputError(f"--n must be > 0, got {n}")
    try:
        seed = int(args.seed)
    except ValueError:
        raise InputError(f"--seed: {args.seed!r} is not an integer") from None
    if args.out and not args.out.lower().endswith(".parquet"):
        raise InputError(f"--out {args.out!r}: suffix must be .parquet")
    duration = positive(args.duration, "--duration")
    preset = get_preset(args.preset)
    try:
        vary = parse_vary(args.vary)
        draws = draw(preset, n, seed, vary, params=params, defaults=not args.no_defaults)
    except VaryError as exc:
        raise InputError(f"--vary {exc}") from None
    with ProgressBar("montecarlo", "run") as bar:
        df = run(draws, preset, params=params, method="reference" if args.reference else "fast",
                 scheduler=args.scheduler, duration=duration, progress=bar)  # fmt: skip
    if args.out:
        with atomic_path(args.out) as tmp:
            df.to_parquet(tmp)
    pct = percentiles(df)
    data = {
        "n": n,
        "seed": seed,
        "method": "reference" if args.reference else "fast",
        "ground_fraction": float(df["ground"].mean()),
        "lateral": df["lat_verdict"].value_counts().to_dict(),
        "long_stable_fraction": float(df["long_stable"].mean()),
        "percentiles": {c: {i: float(v) for i, v in pct[c].items()} for c in pct.columns},
    }
    emit(args, data, pct.T.to_string())
    return 0


def register(sub, add_common) -> None:
    """Add ``montecarlo`` to the CLI.

    Parameters
    ----------
    sub : argparse._SubParsersAction
        From ``add_subparsers``.
    add_common : callable
        Adds the shared options (:func:`parachute.cli_common.add_common`).
    """
    sp = sub.add_parser("montecarlo", help="Monte Carlo ensemble of descents")
    add_common(sp)
    sp.add_argument("--n", required=True, help="number of runs")
    sp.add_argument("--seed", required=True, help="random seed (same seed, same numbers)")
    sp.add_argument("--vary", action="append", default=[], metavar="NAME=uniform(A,B)|normal(MU,SIGMA)")
    sp.add_argument("--no-defaults", action="store_true", help="vary only what --vary names")
    sp.add_argument("--duration", default="400", help="longest run [s] (default 400)")
    sp.add_argument("--out", default=None, metavar="FILE.parquet")
    sp.add_argument("--reference", action="store_true", help="solve_ivp RK45 path (slow)")
    sp.add_argument("--scheduler", default=None, metavar="ADDRESS", help="Dask scheduler address")
    sp.set_defaults(func=cmd_montecarlo)
