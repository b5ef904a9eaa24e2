"""What every ``parachute`` subcommand shares: input errors, parameters, output.

An edge module.  Library functions raise plain ``ValueError``; the commands turn
them into :class:`InputError` with the flag's name, and :func:`parachute.cli.main`
maps each error class to its exit status.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from typing import Sequence

__all__ = [
    "InputError",
    "Parser",
    "clean",
    "emit",
    "parse_sets",
    "resolve_params",
    "add_common",
    "floats",
    "number",
    "positive",
    "ProgressBar",
]


class InputError(ValueError):
    """Bad command-line input (exit status 2)."""


class Parser(argparse.ArgumentParser):
    """An argument parser whose errors are one line and exit status 2."""

    def error(self, message):
        """Raise :class:`InputError` instead of printing the usage and exiting."""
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


def parse_sets(items: Sequence[str]) -> dict[str, str]:
    """``["NAME=VALUE", ...]`` from ``--set`` as a dict of strings.

    Parameters
    ----------
    items : sequence of str
        The ``--set`` values.

    Returns
    -------
    dict

    Raises
    ------
    InputError
        For an item without ``=``.
    """
    out = {}
    for item in items or []:
        if "=" not in item:
            raise InputError(f"--set expects NAME=VALUE, got {item!r}")
        name, value = item.split("=", 1)
        out[name.strip()] = value.strip()
    return out


def resolve_params(args):
    """Parameters from ``--preset``/``--params`` and ``--set``.

    Parameters
    ----------
    args : argparse.Namespace
        With ``preset``, ``preset_given``, ``params`` and ``set``.

    Returns
    -------
    (Parachute, str)
        The parameters and the name of the case.

    Raises
    ------
    ValueError
        For an unknown preset, a bad file or a bad value.
    """
    from .params import load_toml, with_updates
    from .presets import get_preset

    preset = get_preset(args.preset) if args.params is None else None
    if args.params is not None:
        base = get_preset(args.preset).params if args.preset_given else None
        params = load_toml(args.params, base=base)
        name = args.preset if args.preset_given else "custom"
    else:
        params = preset.params
        name = preset.name
    return with_updates(params, parse_sets(args.set)), name


def add_common(sp: argparse.ArgumentParser) -> None:
    """Add ``--preset``, ``--params``, ``--set`` and ``--json`` to a subcommand.

    Parameters
    ----------
    sp : argparse.ArgumentParser
        The subcommand's parser.
    """
    from .params import FIELD_DOCS
    from .presets import PRESET_NAMES

    sp.add_argument("--preset", default=None,
                    help=f"one of: {', '.join(PRESET_NAMES)} (default baseline; see `parachute presets`)")  # fmt: skip
    sp.add_argument("--params", default=None, metavar="FILE.toml", help="parameter file (TOML)")
    sp.add_argument(
        "--set", action="append", default=[], metavar="NAME=VALUE",
        help="change a parameter; names: " + ", ".join(FIELD_DOCS),
    )  # fmt: skip
    sp.add_argument("--json", action="store_true", help="machine-readable output on stdout")


def floats(text: str, what: str) -> list[float]:
    """A comma-separated list of numbers.

    Parameters
    ----------
    text : str
        ``"0.5,1,1.5"``.
    what : str
        The flag, for the message.

    Returns
    -------
    list of float

    Raises
    ------
    InputError
        For a non-number or an empty list.
    """
    try:
        vals = [float(x) for x in text.split(",") if x.strip()]
    except ValueError:
        raise InputError(f"{what}: {text!r} is not a comma-separated list of numbers") from None
    if not vals:
        raise InputError(f"{what}: no values given")
    return vals


def number(text: str, what: str) -> float:
    """One finite number.

    Parameters
    ----------
    text : str
        The value as typed.
    what : str
        The flag, for the message.

    Returns
    -------
    float

    Raises
    ------
    InputError
        For a non-number, inf or nan.
    """
    try:
        val = float(text)
    except ValueError:
        raise InputError(f"{what}: {text!r} is not a number") from None
    if not math.isfinite(val):
        raise InputError(f"{what}: {text!r} must be finite")
    return val


def positive(text: str, what: str) -> float:
    """One finite number > 0.

    Parameters
    ----------
    text : str
        The value as typed.
    what : str
        The flag, for the message.

    Returns
    -------
    float

    Raises
    ------
    InputError
        For a non-number or a value <= 0.
    """
    val = number(text, what)
    if not val > 0:
        raise InputError(f"{what} must be a positive number, got {text!r}")
    return val


class ProgressBar:
    """A tqdm bar on stderr (only when stderr is a terminal) fed by a library callback.

    Parameters
    ----------
    desc : str
        Label of the bar.
    unit : str
        What is counted (``"run"``, ``"s"``).
    enabled : bool, optional
        Force the bar on or off (default: when stderr is a terminal).

    Examples
    --------
    >>> with ProgressBar("demo", "run", enabled=False) as bar:
    ...     bar(5, 10)
    """

    def __init__(self, desc: str, unit: str, enabled: bool | None = None):
        self.desc, self.unit = desc, unit
        self.enabled = sys.stderr.isatty() if enabled is None else enabled
        self._bar = None

    def __enter__(self) -> "ProgressBar":
        return self

    def __call__(self, done: float, total: float) -> None:
        """Advance the bar to ``done`` of ``total``."""
        if not self.enabled:
            return
        if self._bar is None:
            from tqdm import tqdm

            self._bar = tqdm(total=total, unit=self.unit, desc=self.desc, file=sys.stderr,
                             unit_scale=True)  # fmt: skip
        self._bar.update(done - self._bar.n)

    def __exit__(self, *exc) -> None:
        if self._bar is not None:
            self._bar.close()
