"""The reproduction scorecard: every item of the paper, with a status computed from the evidence.

Nothing here types a status.  Every item names the measurement that says whether the
paper's statement holds (a printed number rounds to its print; a claim in words holds in
its measured form); :mod:`parachute.repro.gaps` takes that measurement at every point of the
unprinted inputs (the preset, the corners, a seeded Sobol' sample); :func:`judge` turns
the points where it holds into a status, by the rules below; and :func:`check` verifies
every computed row against its rule once more, raising :class:`ScorecardError`, so a
status that contradicts its rule fails the build (and ``tests/test_scorecard.py``).

``match``
    The statement holds at every gap point, or it depends on no gap input (its case
    is ``None``) and holds.
``match under gap values``
    It holds at some gap points, and one point reproduces it and every other item of
    its case (the items that share its gap inputs) at once; that point is reported.
    The items of a case are taken in the scorecard's order, each narrowing the common
    set of points; an item that would empty it is not a match.
``holds in the model's range``
    As printed it does not hold everywhere (a counterexample exists), but its claim
    ``Claim.in_range`` holds: the statement holds over the range where the model's
    fits mean anything, and every counterexample lies outside it.  It carries the
    counterexample, the range and the note; it is not counted as a match.
``differs, explained``
    It holds at no gap point (the printed value lies outside our range), or only at
    points incompatible with the items before it.  It carries the measurement (its
    range over the gaps) and the explanation.
``not reproducible``
    Nothing printed to compare with (:data:`parachute.repro.paper.NOTHING_PRINTED`), with the
    reason.
``not checkable``
    A statement about the literature, a definition or our own modelling choice
    (:data:`parachute.repro.paper.NOT_CHECKABLE`): listed, never counted as a match.

The parts: :mod:`.claims`, :mod:`.measure`, :mod:`.judging`, :mod:`.report`.
"""

from .claims import STATUSES, COUNTED_AS_MATCH, ScorecardError, Claim, CLAIMS
from .claims import MATCH, GAP, IN_RANGE, DIFFERS, NOT_REPRODUCIBLE, NOT_CHECKABLE_STATUS  # the statuses by name
from .measure import gap_free_measurements
from .judging import judge, judge_all, check, check_coverage, scorecard
from .report import (
    status_counts, to_markdown, book_labels, inputs_table, notebook_labels, result_box, MARS_ENSEMBLE,
    mars_ensemble,
)  # fmt: skip

# The data of the parts, bound here again with their doc-comments so that the API page
# documents them under this package's name (autodoc reads doc-comments of assignments only).

#: The statuses that count as reproducing the paper.
COUNTED_AS_MATCH = COUNTED_AS_MATCH  # noqa: PLW0127 - from .claims

#: How every ``PAPER`` number and ``ITEMS`` entry is measured (items of NOTHING_PRINTED and
#: NOT_CHECKABLE have no claim: they are not measured).
CLAIMS = CLAIMS  # noqa: PLW0127 - from .claims

#: The seeded start-value ensemble of chapter 08 (:func:`mars_ensemble`).
MARS_ENSEMBLE = MARS_ENSEMBLE  # noqa: PLW0127 - from .report

__all__ = [
    "STATUSES", "COUNTED_AS_MATCH", "ScorecardError", "Claim", "CLAIMS", "MARS_ENSEMBLE", "mars_ensemble",
    "gap_free_measurements", "judge", "judge_all", "check", "check_coverage", "scorecard", "status_counts",
    "to_markdown", "book_labels", "inputs_table", "notebook_labels", "result_box",
]  # fmt: skip
