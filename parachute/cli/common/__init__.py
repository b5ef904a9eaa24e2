"""What every ``parachute`` subcommand shares: input errors, parameters, output.

An edge module.  Library functions raise plain ``ValueError``; the commands turn
them into :class:`~parachute.cli.common.InputError` with the flag's name, and :func:`parachute.cli.app.main`
maps each error class to its exit status.

The parts: :mod:`.results`, :mod:`.inputs`, :mod:`.wording`.
"""

from .results import (
    MODEL_WORDS, describe, InputError, Unavailable, ResultError, RESULT_LIMIT, Parser, clean, emit, given_inputs,
    check_results, check_outputs,
)  # fmt: skip
from .inputs import (
    parse_sets, resolve_params, one_line, memory_bytes, check_size, add_common, floats, number, typed,
    check_suffix, count, positive,
)  # fmt: skip
from .wording import ProgressBar, QUANTITIES, fmt, quantity_lines, what_was_run, percent

# The data of the parts, bound here again with their doc-comments so that the API page
# documents them under this package's name (autodoc reads doc-comments of assignments only).

#: How the command line names each registered model (:mod:`parachute.systems.registry`), by
#: its name there; a model not listed is named by its registry name.
MODEL_WORDS = MODEL_WORDS  # noqa: PLW0127 - from .results

#: Largest magnitude a derived result may have.  Speeds, rates, eigenvalues and
#: coefficients of any parachute are far below it; a result past it comes from an
#: input that overflowed the arithmetic.
RESULT_LIMIT = RESULT_LIMIT  # noqa: PLW0127 - from .results

#: Label and unit of every result name a command prints for people (``--json`` keeps the names).
QUANTITIES = QUANTITIES  # noqa: PLW0127 - from .wording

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
