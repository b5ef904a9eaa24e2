"""The ``parachute montecarlo`` subcommand (an edge over :mod:`parachute.ensemble`)."""

from __future__ import annotations

from .cli_common import (
    InputError,
    ProgressBar,
    Unavailable,
    check_outputs,
    check_results,
    emit,
    positive,
    resolve_params,
)

__all__ = ["register", "cmd_montecarlo", "MAX_RUNS"]

#: Most runs one ``montecarlo`` call may ask for (the draws and summaries are held
#: in memory: about 1 kB a run).
MAX_RUNS = 1_000_000


def _check_scheduler(address: str) -> None:
    """Connect to the Dask scheduler once, before any work (exit 6 when it cannot be reached)."""
    import logging

    try:
        from dask.distributed import Client
    except ImportError:
        raise Unavailable("--scheduler needs dask.distributed (pip install 'parachute[dask]')") from None
    logging.getLogger("distributed").setLevel(logging.CRITICAL)  # one line, not its retries
    try:
        with Client(address, timeout="10s"):
            pass
    except Exception as exc:  # noqa: BLE001 - refused, timed out, not a scheduler, bad address
        why = (str(exc).splitlines() or [""])[0][:200]
        raise Unavailable(
            f"--scheduler: cannot reach a Dask scheduler at {address!r} within 10 s ({type(exc).__name__}: {why})"
        ) from None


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
    from .equilibrium import NoEquilibriumError, find_equilibrium
    from .io import atomic_path
    from .presets import get_preset

    params, _ = resolve_params(args)
    try:
        n = int(args.n)
    except ValueError:
        raise InputError(f"--n: {args.n!r} is not an integer") from None
    if not 0 < n <= MAX_RUNS:
        raise InputError(f"--n must be in 1..{MAX_RUNS:,}, got {n:,}")
    try:
        seed = int(args.seed)
    except ValueError:
        raise InputError(f"--seed: {args.seed!r} is not an integer") from None
    if seed < 0:
        raise InputError(f"--seed must be a non-negative integer, got {seed}")
    if args.out and not args.out.lower().endswith(".parquet"):
        raise InputError(f"--out {args.out!r}: suffix must be .parquet")
    duration = positive(args.duration, "--duration")
    if args.scheduler is not None and args.reference:
        raise InputError("--scheduler sends the compiled runs to Dask; --reference runs here: give one of them")
    check_outputs(out=args.out)  # before the run, not after it
    preset = get_preset(args.preset)
    try:
        vary = parse_vary(args.vary)
        draws = draw(preset, n, seed, vary, params=params, defaults=not args.no_defaults)
    except VaryError as exc:
        raise InputError(f"--vary {exc}") from None
    try:  # the nominal case must glide, as for `parachute equilibrium` (exit 3), and in range
        nominal = find_equilibrium(params)
    except NoEquilibriumError as exc:
        raise NoEquilibriumError(f"the nominal case (before any draw): {exc.reason}") from None
    check_results(args, {"nominal": nominal.to_dict()})
    if args.scheduler is not None:
        _check_scheduler(args.scheduler)
    method = "reference" if args.reference else "fast"
    on_error = "record" if args.keep_going else "raise"
    with ProgressBar("montecarlo", "run") as bar:
        df = run(draws, preset, params=params, method=method, scheduler=args.scheduler,
                 duration=duration, progress=bar, on_error=on_error)  # fmt: skip
    ok = df["failed"] == ""
    n_failed = int((~ok).sum())
    if n_failed == n:  # nothing to summarize: fly the first alone to raise its own error (draw N:)
        run(draws.iloc[:1], preset, params=params, method=method, duration=duration)
        raise InputError(f"every one of the {n} draws failed; the first: {df['failed'].iloc[0]}")
    pct = percentiles(df[ok])
    data = {
        "n": n,
        "seed": seed,
        "method": method,
        "failed": n_failed,
        "ground_fraction": float(df.loc[ok, "ground"].mean()),
        "lateral": df.loc[ok, "lat_verdict"].value_counts().to_dict(),
        "long_stable_fraction": float(df.loc[ok, "long_stable"].mean()),
        "percentiles": {c: {i: float(v) for i, v in pct[c].items()} for c in pct.columns},
    }
    check_results(args, data["percentiles"], {"--duration": args.duration})
    if args.out:
        with atomic_path(args.out) as tmp:
            df.to_parquet(tmp)
    text = pct.T.to_string()
    if n_failed:
        import sys

        where = f"in the 'failed' column of {args.out}" if args.out else "in the 'failed' column of --out"
        line = f"{n_failed} of {n} draws failed and are left out of the summary (each reason is {where})"
        print(f"parachute: warning: {line}", file=sys.stderr)
        text += f"\n\n{line}"
    emit(args, data, text)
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
    sp.add_argument("--keep-going", action="store_true",
                    help="record a draw that fails (no glide, integration failure) and go on; "
                         "the summary counts them and leaves them out")  # fmt: skip
    sp.set_defaults(func=cmd_montecarlo)
