"""The ``parachute`` command line.

Exit status: 0 success; 2 bad input (one line on stderr naming the parameter, the
value and what is allowed); 3 no gliding equilibrium; 4 an integration failed.
"""

from __future__ import annotations

import argparse
import sys
from typing import Sequence

import pandas as pd

from . import __version__
from .cli_common import InputError, Parser, add_common, emit, floats, number, resolve_params
from .equilibrium import NoEquilibriumError, find_equilibrium
from .presets import PRESETS

__all__ = ["main", "InputError"]


# ------------------------------------------------------------------ commands
def cmd_equilibrium(args) -> int:
    params, _ = resolve_params(args)
    eq = find_equilibrium(params, args.model)
    emit(args, eq.to_dict(), eq.to_frame().T)
    return 0


def cmd_stability(args) -> int:
    from .stability import analyze

    params, _ = resolve_params(args)
    rep = analyze(params, method=args.method)
    data = rep.to_dict()
    if not args.json:
        lines = ["equilibrium", pd.Series(data["equilibrium"]).to_string(), ""]
        for key in ("longitudinal", "lateral"):
            blk = data[key]
            lines.append(f"{key}: {'stable' if blk['stable'] else 'unstable'}")
            lines.append(pd.DataFrame(blk["modes"]).to_string(index=False))
            lines.append("")
        lines.append(f"lateral criterion (A33 vs A11, Sec. III.C): {data['lateral']['criterion']}")
        lines.append(f"lateral verdict (with the c2 > 0 condition): {data['lateral']['verdict']}")
        emit(args, data, "\n".join(lines))
    else:
        emit(args, data)
    return 0


def cmd_boundary(args) -> int:
    from .stability import boundary

    params, _ = resolve_params(args)
    values = floats(args.values, "--values")
    for v in values:
        ok = v > 0 if args.vary == "density" else v >= 0
        if not ok:
            raise InputError(
                f"--values: {args.vary} must be {'> 0' if args.vary == 'density' else '>= 0'}, got {v!r}"
            )
    df = boundary(params, args.vary, values)
    emit(args, df.to_dict(orient="records"), df)
    return 0


def cmd_apparent_inertia(args) -> int:
    from .inertia import ellipsoid_estimate

    a = number(args.a, "--a")
    c = number(args.c, "--c")
    b = None if args.b is None else number(args.b, "--b")
    for name, val in (("--a", a), ("--c", c), ("--b", b)):
        if val is not None and not val > 0:
            raise InputError(f"{name} must be > 0, got {val!r}")
    est = ellipsoid_estimate(a, c, b)
    emit(args, est.to_dict(), pd.Series(est.to_dict()).to_string())
    return 0


def cmd_presets(args) -> int:
    rows = [
        {"name": p.name, "tables": p.tables, "description": p.description}
        for p in PRESETS.values()
    ]
    emit(args, rows, pd.DataFrame(rows).to_string(index=False))
    return 0


def build_parser() -> argparse.ArgumentParser:
    """The argument parser (public so the docs can show it)."""
    ap = Parser(prog="parachute", description="Parachute dynamic stability with apparent inertia.")
    ap.add_argument("--version", action="version", version=f"parachute {__version__}")
    sub = ap.add_subparsers(dest="command", required=True, parser_class=Parser)

    sp = sub.add_parser("equilibrium", help="gliding equilibrium (Table 2)")
    add_common(sp)
    sp.add_argument("--model", choices=["eaton", "white-wolf"], default="eaton")
    sp.set_defaults(func=cmd_equilibrium)

    sp = sub.add_parser("stability", help="eigenvalues and modes of A_long and A_lat")
    add_common(sp)
    sp.add_argument("--method", choices=["jacobian", "appendix-a"], default="jacobian")
    sp.set_defaults(func=cmd_stability)

    sp = sub.add_parser("boundary", help="minimum C_N_alpha for longitudinal stability (Figs. 6-7)")
    add_common(sp)
    sp.add_argument("--vary", choices=["density", "ai_scale"], required=True)
    sp.add_argument("--values", required=True, metavar="V1,V2,...")
    sp.set_defaults(func=cmd_boundary)

    sp = sub.add_parser("apparent-inertia", help="ellipsoid estimate of K11, K33 (Table 6)")
    sp.add_argument("--a", required=True, help="semi-axis across the canopy [m]")
    sp.add_argument("--c", required=True, help="semi-axis along the canopy axis [m]")
    sp.add_argument("--b", default=None, help="second transverse semi-axis [m] (default a)")
    sp.add_argument("--json", action="store_true")
    sp.set_defaults(func=cmd_apparent_inertia)

    sp = sub.add_parser("presets", help="the paper's cases and their tables")
    sp.add_argument("--json", action="store_true")
    sp.set_defaults(func=cmd_presets)

    from . import cli_ensemble, cli_sim

    cli_sim.register(sub, add_common)
    cli_ensemble.register(sub, add_common)
    try:
        from . import cli_analysis
    except ImportError:  # the atlas and sensitivity commands, while they are being added
        cli_analysis = None
    if cli_analysis is not None:
        cli_analysis.register(sub, add_common)
    return ap


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; returns the exit status."""
    from .simulate import IntegrationError

    ap = build_parser()
    try:
        args = ap.parse_args(argv)
        if hasattr(args, "preset"):
            args.preset_given = args.preset is not None
            if args.preset is None:
                args.preset = "baseline"
        return args.func(args)
    except NoEquilibriumError as exc:
        print(f"parachute: no equilibrium: {exc.reason}", file=sys.stderr)
        return 3
    except IntegrationError as exc:
        print(f"parachute: integration failed: {exc}", file=sys.stderr)
        return 4
    except (InputError, ValueError) as exc:
        print(f"parachute: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("parachute: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
