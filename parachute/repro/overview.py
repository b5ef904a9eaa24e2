"""The scorecard at a glance: every item as one small tile coloured by its status.

The scorecard page lists 67 items as cards, one below the other; this is the compact view
above them (issue 34), one grid a reader takes in at once.  HTML only, for the book.
"""

from __future__ import annotations

import html

import pandas as pd

from .scorecard import STATUSES

__all__ = ["STATUS_CLASSES", "overview_html"]

#: The CSS class of each status (book/_static/scorecard.css colours them).
STATUS_CLASSES = dict(zip(STATUSES, ("sc-match", "sc-gap", "sc-range", "sc-differs", "sc-nr", "sc-nc")))


def overview_html(card: pd.DataFrame) -> str:
    """Every item of the scorecard as a tile, grouped by status, with a legend.

    Parameters
    ----------
    card : pandas.DataFrame
        :func:`parachute.repro.scorecard.scorecard` (columns ``item``, ``status``, ``source``).

    Returns
    -------
    str
        A ``<div class="sc-grid">``: per status a labelled row of tiles, each tile the
        item's key with its source and status as a tooltip.

    Raises
    ------
    ValueError
        If the card has a status outside ``parachute.repro.scorecard.STATUSES``.

    Examples
    --------
    >>> card = pd.DataFrame({"item": ["fig08"], "status": ["match"], "source": ["Fig. 8"]})
    >>> "sc-tile sc-match" in overview_html(card)
    True
    """
    unknown = sorted(set(card["status"]) - set(STATUSES))
    if unknown:
        raise ValueError(f"unknown status {unknown}; use one of {STATUSES}")
    rows = []
    for status in STATUSES:
        items = card[card["status"] == status]
        if items.empty:
            continue
        tiles = "".join(
            f'<span class="sc-tile {STATUS_CLASSES[status]}" title="{html.escape(f"{r.source}: {status}")}">'
            f"{html.escape(r.item)}</span>"
            for r in items.itertuples()
        )
        rows.append(f'<div class="sc-grid-row"><span class="sc-grid-label">{html.escape(status)} '
                    f"({len(items)})</span>{tiles}</div>")  # fmt: skip
    return '<div class="sc-grid">' + "".join(rows) + "</div>"
