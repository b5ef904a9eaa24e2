"""The ``parachute`` command line.

Exit status (:data:`EXIT`):

* 0 success;
* 2 bad input: one line on stderr naming the parameter or flag, the value and what
  is allowed; also a result that is not finite or out of physical range (the line
  names the result and the inputs given that caused it);
* 3 no solution for these inputs: no gliding equilibrium (also for the nominal
  case of ``montecarlo``), or no stability boundary in the searched C_N_alpha
  range (``boundary``);
* 4 an integration failed;
* 5 a file could not be read or written, or stdout was closed early;
* 6 something the command needs is unavailable: the rerun viewer or a display
  (``--spawn``), a Dask scheduler that cannot be reached (``--scheduler``), an
  optional package that is not installed;
* 130 interrupted (Ctrl-C), 143 terminated (SIGTERM) and 129 hung up (SIGHUP, the
  terminal closed): no output file is left half-written;
* 1 an internal error (a bug: please report it with the ``--debug`` traceback).

``montecarlo`` draws that fail are named (``draw N:``) with the status of their
cause; with ``--keep-going`` they are recorded and counted instead.  No traceback
and no warning is shown unless ``--debug`` is given.

Every output file (``--out``, ``--rrd``) is checked before any work starts, and all
of a command's outputs are moved into place together once every one is written.

Start-up stays light: the parser needs only the preset names and the parameter
names, and each command imports what it uses when it runs.
"""

from __future__ import annotations

import sys
from typing import Sequence

from .. import __version__
from ..systems.contract import Capability
from .common import (
    InputError, Parser, add_common, check_results, emit, floats, QUANTITIES, fmt, number, one_line,
    quantity_lines, resolve_params, what_was_run,
)

__all__ = ["main", "build_parser", "InputError", "EXIT"]

#: Exit status by outcome.
EXIT = {
    "ok": 0, "internal": 1, "input": 2, "no_equilibrium": 3, "no_boundary": 3, "integration": 4, "io": 5,
    "unavailable": 6, "interrupt": 130, "terminate": 143, "hangup": 129,
}  # fmt: skip


# ------------------------------------------------------------------ commands
def cmd_equilibrium(args) -> int:
    from ..analysis.equilibrium import find_equilibrium
    from ..systems.registry import model_class
    from ..systems.twobody import check_glide

    params, _ = resolve_params(args)
    model = model_class(params)(params)
    if model.capabilities & Capability.JOINTED:  # the free joint's glide, and the rigid body's beside it
        free = model.equilibrium().to_dict()
        rigid = find_equilibrium(params.rigid(), args.model).to_dict()
        check_glide(free, rigid["V"])  # a "glide" head down at 0.7 m/s is no glide: exit 3
        data = {"free_joint": free, "rigid": rigid}
        check_results(args, data)
        names = ["V", "u", "w", "alpha_deg", "theta_deg", "theta_payload_deg"]
        width = max(len(QUANTITIES[n][0]) for n in names)
        lines = [what_was_run(args, "gliding equilibrium", "two-body model (free joint) beside the rigid body"),
                 f"  {'':<{width}}  {'free joint':>10}  {'rigid':>9}"]  # fmt: skip
        for n in names:
            label, unit = QUANTITIES[n]
            lines.append(f"  {label:<{width}}  {fmt(free.get(n)):>10}  {fmt(rigid.get(n)):>9} {unit}")
        lines.append(f"verdict: with the joint free the system glides at {fmt(free['V'])} m/s "
                     f"({fmt(rigid['V'])} m/s as one rigid body)")  # fmt: skip
        emit(args, data, "\n".join(lines))
        return 0
    eq = find_equilibrium(params, args.model)
    d = eq.to_dict()
    check_results(args, d)
    model = "Eaton's model (Eqs. 14-17)" if args.model == "eaton" else "the White-Wolf closed form"
    lines = [what_was_run(args, "gliding equilibrium", model),
             *quantity_lines(d, ["V", "u", "w", "alpha_deg", "theta_deg"]),
             f"verdict: the system glides at {fmt(d['V'])} m/s, at an angle of attack of {fmt(d['alpha_deg'])} deg"]  # fmt: skip
    emit(args, d, "\n".join(lines))
    return 0


def _jointed_stability(args, model) -> int:
    from ..analysis.equilibrium import find_equilibrium
    from ..studies.rigidity import glide_report
    from ..analysis.stability import analyze
    from ..systems.twobody import check_glide

    params = model.params
    eq = model.equilibrium()
    check_glide(eq.to_dict(), find_equilibrium(params.rigid()).V)
    report = glide_report(model, eq)

    data = {"model": "two-body (9-DoF), free joint", **report}
    rigid = analyze(params.rigid(), method=args.method).to_dict()
    data["rigid"] = rigid
    check_results(args, data)
    if args.json:
        emit(args, data)
        return 0
    lines = [what_was_run(args, "small-disturbance stability", "two-body model (free joint)"),
             "free-joint glide:", *quantity_lines(data["equilibrium"], ["V", "alpha_deg", "theta_deg"]), "",
             f"two-body modes (16 dynamic states): {'stable' if data['stable'] else 'unstable'}",
             *_mode_lines(data["modes"]), ""]  # fmt: skip
    for key, what in (("coning", "coning pair"), ("fast", "fast (joint) pair")):
        if data[key] is not None:
            lines.append(f"{what}: λ = {fmt(data[key][0])} ± {fmt(abs(data[key][1]))}i 1/s")
    lines.append(f"verdict: the two-body glide is {'stable' if data['stable'] else 'unstable'}; as one rigid body "
                 f"it is longitudinally {'stable' if rigid['longitudinal']['stable'] else 'unstable'}, lateral "
                 f"verdict {rigid['lateral']['verdict']} (--json gives its modes under 'rigid')")  # fmt: skip
    emit(args, data, "\n".join(lines))
    return 0


def _mode_lines(modes) -> list[str]:
    """A table of modes for people: eigenvalue, period, damping ratio, time to halve or double."""
    rows = [("  eigenvalue λ [1/s]", "period [s]", "damping ratio", "halves/doubles in [s]", "")]
    for m in modes:
        re_, im = m["re"], m["im"]
        lam = f"{fmt(re_)} ± {fmt(abs(im))}i" if m["kind"] == "oscillatory" else fmt(re_)
        if m["kind"] == "zero" or re_ == 0:
            word, t = "neutral", "-"
        else:
            word, t = ("decays" if re_ < 0 else "grows"), fmt(m["time_to_double_or_half"], 3)
        period = fmt(m["period"], 3) if m["kind"] == "oscillatory" else "-"
        zeta = fmt(m["zeta"], 3) if m["kind"] == "oscillatory" else "-"
        rows.append((f"  {lam}", period, zeta, t, word))
    widths = [max(len(r[i]) for r in rows) for i in range(5)]
    return [f"{r[0]:<{widths[0]}}  {r[1]:>{widths[1]}}  {r[2]:>{widths[2]}}  {r[3]:>{widths[3]}}  {r[4]}".rstrip()
            for r in rows]  # fmt: skip


def cmd_stability(args) -> int:
    from ..systems.registry import model_class
    from ..analysis.stability import analyze

    params, _ = resolve_params(args)
    model = model_class(params)(params)
    if model.capabilities & Capability.JOINTED:
        return _jointed_stability(args, model)
    rep = analyze(params, method=args.method)
    data = rep.to_dict()
    check_results(args, data)
    if not args.json:
        how = "Jacobian of the equations" if args.method == "jacobian" else "Appendix A matrices"
        lines = [what_was_run(args, "small-disturbance stability", how), "glide:",
                 *quantity_lines(data["equilibrium"], ["V", "alpha_deg", "theta_deg"]), ""]  # fmt: skip
        for key in ("longitudinal", "lateral"):
            blk = data[key]
            lines.append(f"{key} modes: {'stable' if blk['stable'] else 'unstable'}")
            lines += [*_mode_lines(blk["modes"]), ""]
        lines.append(f"lateral criterion (A33 vs A11, Sec. III.C): {data['lateral']['criterion']}")
        lines.append(f"verdict: longitudinally {'stable' if data['longitudinal']['stable'] else 'unstable'}; "
                     f"laterally {data['lateral']['verdict']} (with the c2 > 0 condition)")  # fmt: skip
        emit(args, data, "\n".join(lines))
    else:
        emit(args, data)
    return 0


def cmd_boundary(args) -> int:
    from ..analysis.stability import boundary_values

    params, _ = resolve_params(args)
    values = floats(args.values, "--values")
    for v in values:
        ok = v > 0 if args.vary == "density" else v >= 0
        if not ok:
            raise InputError(
                f"--values: {args.vary} must be {'> 0' if args.vary == 'density' else '>= 0'}, got {v!r}"
            )
    vals, cn = boundary_values(params, args.vary, values)
    records = [{args.vary: float(v), "cn_alpha_min": float(c)} for v, c in zip(vals, cn)]
    check_results(args, records, {"--values": args.values})
    label = {"density": ("ρ, density", "kg/m^3"), "ai_scale": ("k, apparent-inertia scale", "")}[args.vary]
    lines = [what_was_run(args, "stability boundary (Figs. 6-7)", f"{len(records)} values of {args.vary}"),
             f"  {label[0] + (' [' + label[1] + ']' if label[1] else ''):>28}  minimum C_Nα for stability [1/deg]"]
    for row in records:
        lines.append(f"  {fmt(row[args.vary]):>28}  {fmt(row['cn_alpha_min']):>10}")
    lines.append(f"verdict: the glide is longitudinally stable where C_Nα exceeds these values "
                 f"({fmt(float(cn.min()))} to {fmt(float(cn.max()))} 1/deg)")  # fmt: skip
    emit(args, records, "\n".join(lines))
    return 0


def cmd_apparent_inertia(args) -> int:
    from ..model.inertia import ellipsoid_estimate

    a = number(args.a, "--a")
    c = number(args.c, "--c")
    b = None if args.b is None else number(args.b, "--b")
    for name, val in (("--a", a), ("--c", c), ("--b", b)):
        if val is not None and not val > 0:
            raise InputError(f"{name} must be > 0, got {val!r}")
    est = ellipsoid_estimate(a, c, b)
    check_results(args, est.to_dict(), {"--a": args.a, "--c": args.c, "--b": args.b})
    shape = f"a = {fmt(a)} m, c = {fmt(c)} m" + (f", b = {fmt(b)} m" if b is not None else "")
    lines = [f"apparent inertia of an ellipsoid (Kidane's estimate, Table 6), semi-axes {shape}",
             *quantity_lines(est.to_dict(), ["K11", "K33", "beta0", "gamma0"])]  # fmt: skip
    emit(args, est.to_dict(), "\n".join(lines))
    return 0


def cmd_presets(args) -> int:
    import pandas as pd

    from ..systems.presets import PRESETS

    rows = [
        {"name": p.name, "tables": p.tables, "description": p.description}
        for p in PRESETS.values()
    ]
    emit(args, rows, pd.DataFrame(rows).to_string(index=False))
    return 0


def build_parser() -> Parser:
    """The argument parser (public so the docs can show it).

    Returns
    -------
    Parser
    """
    from . import (
        analysis as cli_analysis, descent as cli_descent, ensemble as cli_ensemble, identify as cli_identify,
        opening as cli_opening, sim as cli_sim,
    )

    ap = Parser(prog="parachute", description="Parachute dynamic stability with apparent inertia.")
    ap.add_argument("--version", action="version", version=f"parachute {__version__}")
    ap.add_argument("--debug", action="store_true", help="show the traceback of an error")
    sub = ap.add_subparsers(dest="command", required=True, parser_class=Parser)
    for module in (sys.modules[__name__], cli_sim, cli_ensemble, cli_identify, cli_descent, cli_analysis, cli_opening):
        module.register(sub, add_common)  # every subcommand is added by its module's register()
    return ap


def register(sub, add_common) -> None:
    """Add ``equilibrium``, ``stability``, ``boundary``, ``apparent-inertia`` and ``presets``.

    Parameters
    ----------
    sub : argparse._SubParsersAction
        From ``add_subparsers``.
    add_common : callable
        Adds the shared options (:func:`parachute.cli.common.add_common`).
    """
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


class _Terminated(BaseException):
    """SIGTERM or SIGHUP, raised in the main thread so that open writes clean up (no .part file)."""

    def __init__(self, signum: int = 15):
        super().__init__(signum)
        self.signum = signum


def _on_sigterm(signum, frame):
    raise _Terminated(signum)


def _exit_status(exc: BaseException) -> tuple[int, str]:
    """The exit status and the one line to print for an exception of a command."""
    if getattr(exc, "wraps_cause", False):  # a drawn run's failure (ensemble.DrawError): its cause's
        code, line = _exit_status(exc.cause)
        return code, line.replace("parachute: ", f"parachute: draw {exc.run}: ", 1)
    if isinstance(getattr(type(exc), "exit_status", None), int):  # the error says its own status
        return type(exc).exit_status, f"parachute: {type(exc).exit_words}: {exc}"
    if isinstance(exc, ImportError) and getattr(exc, "name", None):
        top = exc.name.split(".")[0]
        extra = {"rerun": "viz", "distributed": "dask", "dask": "dask"}.get(top)
        hint = f" (pip install 'parachute[{extra}]')" if extra else ""
        return EXIT["unavailable"], f"parachute: unavailable: this command needs the package {top!r}{hint}"
    if isinstance(exc, ValueError):
        return EXIT["input"], f"parachute: error: {exc}"
    if isinstance(exc, OverflowError):
        return EXIT["input"], f"parachute: error: a result overflows for these inputs ({exc})"
    if isinstance(exc, ZeroDivisionError):
        return EXIT["input"], f"parachute: error: these inputs divide by zero ({exc})"
    if isinstance(exc, MemoryError):
        return EXIT["input"], "parachute: error: out of memory; ask for a smaller run"
    if isinstance(exc, BrokenPipeError):
        return EXIT["io"], "parachute: stdout was closed before the output was written (broken pipe)"
    if isinstance(exc, OSError):
        where = f" {exc.filename!r}" if getattr(exc, "filename", None) else ""
        return EXIT["io"], f"parachute: I/O error{where}: {exc.strerror or exc}"
    if isinstance(exc, KeyboardInterrupt):
        return EXIT["interrupt"], "parachute: interrupted"
    if isinstance(exc, _Terminated):
        if exc.signum == getattr(__import__("signal"), "SIGHUP", None):
            return EXIT["hangup"], "parachute: hung up (SIGHUP)"
        return EXIT["terminate"], "parachute: terminated"
    return 1, f"parachute: internal error: {type(exc).__name__}: {exc} (run with --debug for the traceback)"


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line.

    Parameters
    ----------
    argv : sequence of str, optional
        The arguments (default ``sys.argv[1:]``).

    Returns
    -------
    int
        The exit status (:data:`EXIT`).
    """
    import signal
    import threading
    import warnings

    argv = list(sys.argv[1:] if argv is None else argv)
    debug = "--debug" in argv
    previous = {}
    if threading.current_thread() is threading.main_thread():
        for name in ("SIGTERM", "SIGHUP"):
            if hasattr(signal, name):
                sig = getattr(signal, name)
                previous[sig] = signal.signal(sig, _on_sigterm)
    with warnings.catch_warnings():
        if not debug:  # overflow and the like are caught by the result checks; one line only
            warnings.simplefilter("ignore")
        try:
            return _main(argv, debug)
        finally:
            for sig, handler in previous.items():
                signal.signal(sig, handler)


def _main(argv: list[str], debug: bool) -> int:
    try:
        ap = build_parser()
        args = ap.parse_args(argv)
        if hasattr(args, "preset"):
            args.preset_given = args.preset is not None
            if args.preset is None:
                args.preset = "baseline"
        try:
            return args.func(args)
        except (OverflowError, ZeroDivisionError, FloatingPointError, ValueError) as exc:
            if isinstance(exc, ValueError) and (isinstance(exc, InputError) or not _foreign(exc)):
                raise  # our own messages already name the input
            from .common import ResultError, given_inputs

            inputs = given_inputs(args)
            cause = f"; check {', '.join(inputs)}" if inputs else ""
            if isinstance(exc, OverflowError):
                what = "the arithmetic overflows"
            elif isinstance(exc, ValueError):  # numpy/scipy refusing what the inputs led to
                what = "a computation fails"
            else:
                what = "the arithmetic divides by zero"
            raise ResultError(f"{what} for these inputs ({one_line(exc)}){cause}") from exc
        except Exception as exc:  # noqa: BLE001 - re-raised unless it quotes an overflowed value as its reason
            code, line = _exit_status(exc)
            if code not in (EXIT["no_equilibrium"], EXIT["integration"]) or not _NONFINITE.search(line):
                raise
            from .common import ResultError, given_inputs

            inputs = given_inputs(args)
            cause = f"; check {', '.join(inputs)}" if inputs else ""
            raise ResultError(f"the arithmetic overflows for these inputs (a value of the model is not finite), "
                              f"so there is no {'equilibrium' if code == 3 else 'trajectory'} to report"
                              f"{cause}") from exc  # fmt: skip
    except SystemExit:
        raise
    except BaseException as exc:  # noqa: BLE001 - every failure gets its status and one line
        if debug:
            import traceback

            traceback.print_exc()
        code, line = _exit_status(exc)
        if isinstance(exc, BrokenPipeError):
            _silence_stdout()
        print(one_line(line), file=sys.stderr)  # a library's message may hold a newline
        return code


#: A non-finite number quoted in a message (``= -inf m``, ``nan``): an overflow, never a reason.
_NONFINITE = __import__("re").compile(r"(?<![\w.])[-+]?(?:nan|inf)(?![\w])", __import__("re").IGNORECASE)


def _foreign(exc: BaseException) -> bool:
    """Whether ``exc`` was raised outside this package (numpy, scipy: no input named)."""
    import os

    tb = exc.__traceback__
    if tb is None:
        return False
    while tb.tb_next is not None:
        tb = tb.tb_next
    here = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))  # the package
    return not os.path.abspath(tb.tb_frame.f_code.co_filename).startswith(here + os.sep)


def _silence_stdout() -> None:
    """Point stdout at /dev/null so that the exit's flush does not fail again."""
    import os

    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
    except (OSError, ValueError):  # pragma: no cover - stdout without a descriptor
        pass


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
