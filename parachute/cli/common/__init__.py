"""What every ``parachute`` subcommand shares: input errors, parameters, output.

An edge module.  Library functions raise plain ``ValueError``; the commands turn
them into :class:`~parachute.cli.common.InputError` with the flag's name, and :func:`parachute.cli.app.main`
maps each error class to its exit status.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from typing import Sequence

__all__ = [
    "MODEL_WORDS",
    "describe",
    "InputError",
    "Unavailable",
    "Parser",
    "clean",
    "emit",
    "parse_sets",
    "resolve_params",
    "add_common",
    "floats",
    "number",
    "positive",
    "count",
    "typed",
    "check_suffix",
    "ProgressBar",
    "ResultError",
    "check_results",
    "check_outputs",
    "given_inputs",
    "RESULT_LIMIT",
    "one_line",
    "memory_bytes",
    "check_size",
    "QUANTITIES",
    "fmt",
    "quantity_lines",
    "what_was_run",
    "percent",
]


#: How the command line names each registered model (:mod:`parachute.systems.registry`), by
#: its name there; a model not listed is named by its registry name.
MODEL_WORDS = {"rigid": "rigid (6-DoF)", "two-body": "two-body (9-DoF)"}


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
_MAY_BE_ABSENT = {"t_ground_payload", "V_ground_payload"}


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
            if str(k) in _MAY_BE_ABSENT and _is_number(v) and math.isnan(v):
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


# ------------------------------------------------------------------ summaries for people
#: Label and unit of every result name a command prints for people (``--json`` keeps the names).
QUANTITIES: dict[str, tuple[str, str]] = {
    "t_end": ("flight time", "s"),
    "V_end": ("speed at the end", "m/s"),
    "cone_deg_max": ("largest cone angle", "deg"),
    "omega_deg_s_min": ("angular rate Ω, least", "deg/s"),
    "omega_deg_s_p5": ("angular rate Ω, 5th percentile", "deg/s"),
    "omega_deg_s_median": ("angular rate Ω, median", "deg/s"),
    "omega_deg_s_p95": ("angular rate Ω, 95th percentile", "deg/s"),
    "omega_deg_s_max": ("angular rate Ω, largest", "deg/s"),
    "joint_deg_max": ("largest joint angle (payload off the axis)", "deg"),
    "joint_deg_median": ("median joint angle", "deg"),
    "t_ground_payload": ("payload on the ground after", "s"),
    "V_ground_payload": ("payload's speed at the ground", "m/s"),
    "u": ("u, speed along body x", "m/s"),
    "v": ("v, speed along body y", "m/s"),
    "w": ("w, speed along body z", "m/s"),
    "V": ("V, glide speed", "m/s"),
    "alpha_deg": ("α, angle of attack", "deg"),
    "theta_deg": ("θ, pitch angle", "deg"),
    "theta_payload_deg": ("θ of the payload", "deg"),
    "residual": ("residual of the equations", "1/s"),
    "cn_alpha_min": ("minimum C_Nα for stability", "1/deg"),
    "K11": ("K11 = K22, apparent mass across", "-"),
    "K33": ("K33, apparent mass along the axis", "-"),
    "beta0": ("β0, ellipsoid integral", "-"),
    "gamma0": ("γ0, ellipsoid integral", "-"),
}


def fmt(value, digits: int = 4) -> str:
    """A number for people: ``digits`` significant digits, plain notation from 1e-3 to 1e6.

    Parameters
    ----------
    value : float or None
        The number (None, nan or inf print as ``-``).
    digits : int
        Significant digits (4: the paper prints V = 8.425 m/s).

    Returns
    -------
    str

    Examples
    --------
    >>> fmt(8.425485142211578), fmt(59.97548102419163), fmt(0.0), fmt(1234567.0)
    ('8.425', '59.98', '0', '1.235e+06')
    """
    if isinstance(value, bool):
        return "yes" if value else "no"
    if value is None or not math.isfinite(float(value)):
        return "-"
    v = float(value)
    if v == 0:
        return "0"
    mag = math.floor(math.log10(abs(v)))
    if -3 <= mag < 6:
        text = f"{v:.{max(0, digits - 1 - mag)}f}"
        if text.lstrip("-").rstrip("0").rstrip(".") in ("", "0"):
            return "0"
        return text
    return f"{v:.{digits}g}"


def quantity_lines(values: dict, names=None, indent: str = "  ") -> list[str]:
    """``label  value unit`` lines, aligned, for the names of :data:`QUANTITIES`.

    Parameters
    ----------
    values : dict
        Name to number.
    names : sequence of str, optional
        Which to print, in order (default every name of ``values`` with a label).
    indent : str
        Prefix of each line.

    Returns
    -------
    list of str
    """
    names = [n for n in (names or values) if n in values and n in QUANTITIES
             and not (n in _MAY_BE_ABSENT and fmt(values[n]) == "-")]  # an event that did not happen: no line
    width = max((len(QUANTITIES[n][0]) for n in names), default=0)
    out = []
    for n in names:
        label, unit = QUANTITIES[n]
        out.append(f"{indent}{label:<{width}}  {fmt(values[n]):>9} {unit if unit != '-' else ''}".rstrip())
    return out


def what_was_run(args, command: str, extra: str = "") -> str:
    """The line saying what was run: the command, the case and its table, the inputs changed.

    Parameters
    ----------
    args : argparse.Namespace
        Reads ``preset``, ``params`` and ``set`` where present.
    command : str
        What the command computes (``"gliding equilibrium"``).
    extra : str, optional
        More, after a comma (``"n = 1,000 runs, seed 1"``).

    Returns
    -------
    str
    """
    parts = [command]
    preset = getattr(args, "preset", None)
    if preset is not None:
        from ...systems.presets import PRESETS

        p = PRESETS.get(preset)
        parts.append(f"of {preset}" + (f" ({p.tables})" if p is not None and p.tables else ""))
    if getattr(args, "params", None):
        parts.append(f"from {args.params}")
    line = " ".join(parts)
    sets = list(getattr(args, "set", None) or [])
    if sets:
        line += ", with " + ", ".join(sets)
    if extra:
        line += ", " + extra
    return line


def percent(fraction: float) -> str:
    """A fraction as a percentage for people (``0.996`` -> ``"99.6 %"``).

    Parameters
    ----------
    fraction : float

    Returns
    -------
    str
    """
    if fraction is None or not math.isfinite(fraction):
        return "-"
    pc = 100.0 * fraction
    return f"{pc:.0f} %" if pc in (0.0, 100.0) or abs(pc - round(pc)) < 1e-9 else f"{pc:.1f} %"
