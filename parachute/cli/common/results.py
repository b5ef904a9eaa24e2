"""The command line's errors, its parser, JSON output and the checks of every result before it is printed.

Part of :mod:`parachute.cli.common` (what every ``parachute`` subcommand shares).
"""

from __future__ import annotations

import json
import math
import sys

import argparse

__all__ = ["MODEL_WORDS", "describe", "InputError", "Unavailable", "ResultError", "RESULT_LIMIT", "Parser", "clean", "emit", "given_inputs", "check_results", "check_outputs"]


#: How the command line names each registered model (:mod:`parachute.systems.registry`), by
#: its name there; a model not listed is named by its registry name.
MODEL_WORDS = {"rigid": "rigid (6-DoF)", "two-body": "two-body (9-DoF)", "inflating": "inflating (6-DoF, growing apparent mass)",
               "two-body-inflating": "inflating two-body (9-DoF, growing apparent mass)"}


def describe(model: type) -> dict[str, str]:
    """A model class in words, from its registry entry and its declared capabilities.

    Parameters
    ----------
    model : type
        A registered model class, or a subclass of one.

    Returns
    -------
    dict
        ``description`` (what it is), ``compiled_step`` (the compiled path's step) and
        ``stability_of`` (whose small-disturbance stability an ensemble's verdicts give).
    """
    from ...systems.contract import Capability
    from ...systems.registry import MODELS

    entry = next((e for e in MODELS.values() if e.model in model.__mro__), None)
    name = entry.name if entry is not None else model.__name__
    caps = model.capabilities
    return {
        "description": MODEL_WORDS.get(name, name),
        "compiled_step": "RK45, or ROS34PW2 where the joint damper is stiff" if caps & Capability.STIFF_DAMPER
        else "RK45",
        "stability_of": "the same system as one rigid body" if caps & Capability.JOINTED else "the model flown",
    }


class InputError(ValueError):
    """Bad command-line input (exit status 2)."""

    #: The exit status and the words before the message.
    exit_status, exit_words = 2, "error"


class Unavailable(RuntimeError):
    """Something the command needs is not there: a viewer, a display, a scheduler (exit 6)."""

    #: The exit status and the words before the message.
    exit_status, exit_words = 6, "unavailable"


class ResultError(InputError):
    """A derived result is not finite or out of any physical range (exit status 2).

    The inputs caused it (an overflow or a nonsensical combination), so it counts
    as bad input; the message names the result and the inputs that were given.
    """


#: Largest magnitude a derived result may have.  Speeds, rates, eigenvalues and
#: coefficients of any parachute are far below it; a result past it comes from an
#: input that overflowed the arithmetic.
RESULT_LIMIT = 1e30

#: Speed of light [m/s]: no speed result may exceed it.
_LIGHT = 299_792_458.0
_SPEEDS = {"u", "v", "w", "V", "V_end"}
#: Results that are legitimately infinite (a real mode has no period; a zero
#: eigenvalue never doubles): checked through the eigenvalues they come from.
_MAY_BE_INFINITE = {"period", "time_to_double_or_half", "zeta"}
#: Times of events that may not happen in a run (NaN then; ``--json`` prints null, a summary "-").
MAY_BE_ABSENT = {"t_ground_payload", "V_ground_payload"}


class Parser(argparse.ArgumentParser):
    """An argument parser whose errors are one line and exit status 2."""

    def error(self, message):
        """Raise :class:`~parachute.cli.common.InputError` instead of printing the usage and exiting.

        Parameters
        ----------
        message : str
            argparse's message (it names the flag).

        Raises
        ------
        InputError
            Always.
        """
        # a type= parser's message names its flag already: "argument --n: --n must be ..." once
        head, _, rest = message.partition(": ")
        if head.startswith("argument ") and rest.startswith(head.split()[-1].split("/")[0]):
            message = rest
        raise InputError(message)


def clean(obj):
    """Make floats JSON-safe: inf and nan become null.

    Parameters
    ----------
    obj : object
        Floats, dicts, lists and tuples of them, or anything else (returned as is).

    Returns
    -------
    object
    """
    if isinstance(obj, float):
        return obj if math.isfinite(obj) else None
    if isinstance(obj, dict):
        return {k: clean(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [clean(v) for v in obj]
    return obj


def emit(args, data, table=None) -> None:
    """Print ``data`` as JSON (``--json``) or ``table`` as text on stdout.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed arguments (reads ``args.json``).
    data : object
        What ``--json`` prints.
    table : pandas.DataFrame or str, optional
        What a reader sees otherwise.
    """
    if args.json:
        json.dump(clean(data), sys.stdout, indent=2, allow_nan=False)
        sys.stdout.write("\n")
    else:
        text = table if isinstance(table, str) else table.to_string()
        sys.stdout.write(text + "\n")


def given_inputs(args, flags: dict[str, object] | None = None) -> list[str]:
    """The inputs the user typed, as ``--set NAME=VALUE`` etc., extreme values first.

    Parameters
    ----------
    args : argparse.Namespace
        Reads ``set``, ``params`` and ``disturb`` where present.
    flags : dict, optional
        Further ``{"--flag": value}`` inputs of the command.

    Returns
    -------
    list of str
        The inputs whose magnitude is past 1e12 or below 1e-12 (the likely cause
        of an overflow) when there are any, else every input given.
    """
    items: list[tuple[str, str]] = []
    for item in getattr(args, "set", None) or []:
        items.append((f"--set {item}", item.split("=", 1)[-1]))
    for item in getattr(args, "disturb", None) or []:
        items.append((f"--disturb {item}", item.split("=", 1)[-1]))
    for flag, value in (flags or {}).items():
        if value is not None:
            items.append((f"{flag} {value}", str(value)))
    if getattr(args, "params", None):
        items.append((f"--params {args.params}", ""))

    def extreme(text: str) -> bool:
        try:
            v = abs(float(text))
        except ValueError:
            return False
        return not math.isfinite(v) or v > 1e12 or 0 < v < 1e-12

    wild = [label for label, value in items if extreme(value)]
    return wild or [label for label, _ in items]


def check_results(args, data, flags: dict[str, object] | None = None) -> None:
    """Refuse to print a result that is not finite or out of physical range.

    Every number in ``data`` (nested dicts and lists) must be finite and at most
    :data:`RESULT_LIMIT` in magnitude, and a speed (``u, v, w, V``) at most the
    speed of light; a mode's period, doubling time and damping ratio may be
    infinite (they follow from its eigenvalue, which is checked).

    Parameters
    ----------
    args : argparse.Namespace
        The parsed arguments (the inputs are named from them).
    data : object
        The result, as the command would print it with ``--json``.
    flags : dict, optional
        The command's own numeric flags, ``{"--a": "1e200"}``.

    Raises
    ------
    ResultError
        Naming the first bad result and the inputs that were given.
    """
    bad = _first_bad(data, "")
    if bad is None:
        return
    where, value, why = bad
    inputs = given_inputs(args, flags)
    cause = f"; check {', '.join(inputs)}" if inputs else ""
    raise ResultError(f"the result {where} = {value!r} {why}: the inputs are out of the model's range{cause}")


def _first_bad(obj, where: str):
    """(name, value, why) of the first number of ``obj`` out of range, else None."""
    if isinstance(obj, dict):
        for k, v in obj.items():
            name = f"{where}.{k}" if where else str(k)
            if str(k) in MAY_BE_ABSENT and _is_number(v) and math.isnan(v):
                continue
            if str(k) in _MAY_BE_INFINITE and _is_number(v):
                if math.isnan(v) and str(k) != "zeta":
                    return name, v, "is not a number"
                continue
            found = _first_bad(v, name)
            if found is not None:
                return found
        return None
    if isinstance(obj, (list, tuple)):
        for i, v in enumerate(obj):
            found = _first_bad(v, f"{where}[{i}]")
            if found is not None:
                return found
        return None
    if not _is_number(obj):
        return None
    value = float(obj)
    where = where or "value"
    if not math.isfinite(value):
        return where, value, "is not finite"
    if abs(value) > RESULT_LIMIT:
        return where, value, f"is past any physical range (|x| > {RESULT_LIMIT:g})"
    leaf = where.rsplit(".", 1)[-1].split("[", 1)[0]
    if leaf in _SPEEDS and abs(value) > _LIGHT:
        return where, value, "m/s exceeds the speed of light"
    return None


def _is_number(v) -> bool:
    import numbers

    return isinstance(v, numbers.Real) and not isinstance(v, bool)


def check_outputs(**flags: str | None) -> None:
    """Check every output file before any work (see :func:`parachute.io.files.check_writable`).

    Parameters
    ----------
    **flags : str or None
        ``out="x.csv", rrd=None``: flag name (without ``--``) to path.

    Raises
    ------
    InputError
        Naming the flag and why the file cannot be written.
    """
    import os

    from ...io.files import check_writable

    seen: dict[str, str] = {}
    for flag, path in flags.items():
        if path is None:
            continue
        try:
            check_writable(path)
        except ValueError as exc:
            raise InputError(f"--{flag}: {exc}") from None
        key = os.path.abspath(path)
        if key in seen:
            raise InputError(f"--{seen[key]} and --{flag} name the same file {path!r}")
        seen[key] = flag

