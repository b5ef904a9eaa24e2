"""Reading the command line: ``--set``, parameter files, presets, numbers, counts, suffixes and memory.

Part of :mod:`parachute.cli.common` (what every ``parachute`` subcommand shares).
"""

from __future__ import annotations

import math
import sys
from typing import Sequence

import argparse

from .results import InputError

__all__ = ["parse_sets", "resolve_params", "one_line", "memory_bytes", "check_size", "add_common", "floats", "number", "typed", "check_suffix", "count", "positive"]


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
        For an item without ``=``, an empty name, or a name given twice.
    """
    out: dict[str, str] = {}
    for item in items or []:
        if "=" not in item:
            raise InputError(f"--set expects NAME=VALUE, got {item!r}")
        name, value = (part.strip() for part in item.split("=", 1))
        if not name:
            raise InputError(f"--set {item!r}: the name before '=' is empty")
        if name in out:
            raise InputError(f"--set {name} is given twice ({out[name]!r} and {value!r}); give it once")
        out[name] = value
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
        For an unknown preset, a bad file or a bad value (also a subnormal ``--set``
        value: nonzero, below 2.2e-308, a few digits of precision).
    """
    from ...model.params import with_updates
    from ...systems.presets import PRESETS, get_preset
    from ...systems.registry import load_toml

    preset = get_preset(args.preset) if args.params is None else None
    if args.params is not None:
        base = get_preset(args.preset).params if args.preset_given else None
        params = load_toml(args.params, base=base)
        name = args.preset if args.preset_given else "custom"
        own = type(get_preset(args.preset).params)
        if type(params) is not own:  # a file of another model than the preset's: fly that model's counterpart
            fits = [k for k, v in PRESETS.items() if type(v.params) is type(params)]
            counterpart = next((k for k in fits if k.startswith(f"{args.preset}-")), None)
            if counterpart is None:
                raise InputError(f"--params {args.params}: a {type(params).__name__} parameter file needs a "
                                 f"preset of its model (--preset {' or '.join(fits) or '...'})")  # fmt: skip
            args.preset = counterpart
    else:
        params = preset.params
        name = preset.name
    sets = parse_sets(args.set)
    for key, text in sets.items():
        try:
            value = float(text)
        except ValueError:
            continue  # with_updates names it
        if 0.0 < abs(value) < sys.float_info.min:
            raise InputError(
                f"--set {key}={text}: {key} = {value!r} is subnormal (nonzero but below "
                f"{sys.float_info.min:.3g}), where floats keep only a few digits; use 0 or a larger value"
            )
    params = with_updates(params, sets)
    params.check_physical()  # before any work: a two-body joint no integrator resolves, no room for the payload
    return params, name


def one_line(text: str) -> str:
    """``text`` on one line: a library's message may hold newlines and runs of spaces.

    Parameters
    ----------
    text : str

    Returns
    -------
    str
    """
    return " ".join(str(text).split())


def memory_bytes() -> int:
    """The machine's physical memory [bytes] (8 GiB where it cannot be read).

    Returns
    -------
    int
    """
    import os

    try:
        return int(os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES"))
    except (ValueError, OSError, AttributeError):  # pragma: no cover - not POSIX
        return 8 * 2**30


def check_size(flag: str, what: str, estimate: float) -> None:
    """Refuse a run whose estimated memory passes half the machine's, before any allocation.

    Parameters
    ----------
    flag : str
        The flag that sets the size (for the message).
    what : str
        What is counted, with its count (``"1,000,000 x 1,000,000 cells"``).
    estimate : float
        Estimated memory [bytes].

    Raises
    ------
    InputError
        Naming the flag, the estimate and the machine's memory.
    """
    limit = memory_bytes() / 2
    if estimate > limit:
        raise InputError(f"{flag}: {what} would need about {_bytes(estimate)} of memory, more than half of "
                         f"this machine's {_bytes(memory_bytes())}; ask for a smaller run")  # fmt: skip


def _bytes(n: float) -> str:
    for unit, size in (("PB", 2**50), ("TB", 2**40), ("GB", 2**30), ("MB", 2**20)):
        if n >= size:
            return f"{n / size:,.3g} {unit}"
    return f"{n / 2**10:.3g} kB"


class _PresetOption(argparse._StoreAction):
    """``--preset NAME``; its help lists the presets as they are when it is shown (one added
    at run time too), and building the parser builds none of them."""

    @property
    def help(self) -> str:
        from ...systems.presets import PRESETS

        return f"one of: {', '.join(PRESETS)} (default baseline; see `parachute presets`)"

    @help.setter
    def help(self, value) -> None:  # argparse sets it; the property gives it
        pass


def add_common(sp: argparse.ArgumentParser) -> None:
    """Add ``--preset``, ``--params``, ``--set`` and ``--json`` to a subcommand.

    Parameters
    ----------
    sp : argparse.ArgumentParser
        The subcommand's parser.
    """
    from ...model.params import FIELD_DOCS, TWO_BODY_FIELD_DOCS

    sp.add_argument("--preset", default=None, action=_PresetOption)
    sp.add_argument("--params", default=None, metavar="FILE.toml", help="parameter file (TOML)")
    sp.add_argument(
        "--set", action="append", default=[], metavar="NAME=VALUE",
        help="change a parameter; names: " + ", ".join(FIELD_DOCS)
        + "; the two-body (9-DoF) presets also: " + ", ".join(TWO_BODY_FIELD_DOCS),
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
        For a non-number, inf or nan, or an empty list.
    """
    try:
        vals = [float(x) for x in text.split(",") if x.strip()]
    except ValueError:
        raise InputError(f"{what}: {text!r} is not a comma-separated list of numbers") from None
    if not vals:
        raise InputError(f"{what}: no values given")
    for v in vals:
        if not math.isfinite(v):
            raise InputError(f"{what}: every value must be finite, got {v!r}")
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


def typed(parse, flag: str, *limits):
    """An argparse ``type=`` that parses a flag's text with ``parse(text, flag, *limits)``.

    Parameters
    ----------
    parse : callable
        :func:`count`, :func:`number` or :func:`positive`: raises :class:`InputError`
        naming the flag.
    flag : str
        The flag, for the message (``"--n"``).
    *limits
        Passed on (``count``'s minimum and maximum).

    Returns
    -------
    callable
        ``convert(text)``, raising ``argparse.ArgumentTypeError`` with ``parse``'s message.
    """

    def convert(text):
        try:
            return parse(text, flag, *limits)
        except InputError as exc:
            raise argparse.ArgumentTypeError(str(exc)) from None

    convert.__name__ = parse.__name__
    return convert


def check_suffix(path: str | None, allowed: tuple[str, ...]) -> None:
    """Refuse an output file whose suffix is not one of ``allowed`` (before any work).

    Parameters
    ----------
    path : str or None
        The output file as given (None: no such output).
    allowed : tuple of str
        Accepted suffixes, lower case with the dot (``(".csv", ".parquet")``).

    Raises
    ------
    InputError
        Naming the file and the accepted suffixes.
    """
    if path is not None and not path.lower().endswith(allowed):
        raise InputError(f"output file {path!r}: suffix must be one of {', '.join(allowed)}")


def count(text: str, what: str, minimum: int = 0, maximum: int | None = None) -> int:
    """One integer in ``[minimum, maximum]`` (``--n``, ``--seed``).

    Parameters
    ----------
    text : str
        The value as typed.
    what : str
        The flag, for the message.
    minimum : int
        Smallest accepted value (0: a non-negative integer).
    maximum : int, optional
        Largest accepted value.

    Returns
    -------
    int

    Raises
    ------
    InputError
        For a non-integer ("1.5", "1e3") or a value out of range.
    """
    try:
        val = int(text)
    except ValueError:
        raise InputError(f"{what}: {text!r} is not an integer") from None
    if maximum is not None and not minimum <= val <= maximum:
        raise InputError(f"{what} must be in {minimum}..{maximum:,}, got {val:,}")
    if val < minimum:
        raise InputError(f"{what} must be a non-negative integer, got {val}" if minimum == 0
                         else f"{what} must be >= {minimum}, got {val}")  # fmt: skip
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

