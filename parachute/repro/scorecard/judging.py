"""Statuses from the measurements by their rules, and the check of every row against its rule.

Part of :mod:`parachute.repro.scorecard` (its docstring gives the rule of each status).
"""

from __future__ import annotations

import functools

import numpy as np
import pandas as pd

from ..paper import FIGURES, ITEMS, NOTHING_PRINTED, NOT_CHECKABLE, PAPER, TABLES

from .claims import CLAIMS, COUNTED_AS_MATCH, Claim, DIFFERS, GAP, IN_RANGE, MATCH, NOT_CHECKABLE_STATUS, NOT_REPRODUCIBLE, STATUSES, ScorecardError
from .measure import holds_where, gap_free_measurements

__all__ = ["judge", "judge_all", "check", "check_coverage", "scorecard"]


def judge(key: str, claim: Claim, holds: np.ndarray, common: np.ndarray,
          in_range: np.ndarray | None = None) -> tuple[str, int | None, np.ndarray]:  # fmt: skip
    """The status of one measured item, by the rules of the module docstring.

    Parameters
    ----------
    key : str
        The item.
    claim : Claim
        How it is measured.
    holds : numpy.ndarray of bool
        Whether it holds at each point of its case (one point when ``claim.case`` is None).
    common : numpy.ndarray of bool
        The points of its case where every earlier item counted as a match holds.
    in_range : numpy.ndarray of bool, optional
        Whether ``Claim.in_range`` holds at each point (for a claim that has one).

    Returns
    -------
    (str, int or None, numpy.ndarray)
        The status, the reported point (``match under gap values``), and the common
        points after this item.
    """
    holds = np.asarray(holds, dtype=bool)
    if holds.all():
        return MATCH, None, common & holds
    if in_range is not None and np.asarray(in_range, dtype=bool).all():
        return IN_RANGE, None, common
    joint = common & holds
    if claim.case is not None and joint.any():
        return GAP, int(np.flatnonzero(joint)[0]), joint
    return DIFFERS, None, common


def _items():
    return list(PAPER) + list(ITEMS)


@functools.lru_cache(maxsize=1)
def _evidence():
    from .. import gaps

    sw = gaps.load()
    return sw, gap_free_measurements()


def judge_all(sweep: dict | None = None, free: dict | None = None) -> pd.DataFrame:
    """Every item's status, reported point and range over the gaps, from the measurements.

    Parameters
    ----------
    sweep : dict, optional
        ``{case: DataFrame}`` of :func:`parachute.repro.gaps.sweep` (default the cached sweep).
    free : dict, optional
        :func:`gap_free_measurements` (default computed).

    Returns
    -------
    pandas.DataFrame
        One row per item: ``item, case, status, point, holds_at, n_points, range,
        ours, note, reason, evidence``.
    """
    if sweep is None or free is None:
        sw, fr = _evidence()
        sweep = sw["cases"] if sweep is None else sweep
        free = fr if free is None else free
    measured = {}
    for key in _items():
        if key in CLAIMS and key not in NOTHING_PRINTED and key not in NOT_CHECKABLE:
            claim = CLAIMS[key]
            data = pd.DataFrame([free]) if claim.case is None else sweep[claim.case]
            measured[key] = (claim, data, holds_where(key, claim, data[claim.holds]))
    # the items of a case narrow one common set of points, those that hold at the most points first
    # (ties in the scorecard's order)
    common = {case: np.ones(len(df), dtype=bool) for case, df in sweep.items()}
    judged = {}
    for key in sorted(measured, key=lambda k: -measured[k][2].mean()):
        claim, _, holds = measured[key]
        data = measured[key][1]
        in_range = data[claim.in_range].to_numpy(bool) if claim.in_range else None
        judged[key] = judge(key, claim, holds, common.get(claim.case, np.ones(1, dtype=bool)), in_range)
        if claim.case is not None:
            common[claim.case] = judged[key][2]
    rows = []
    for key in _items():
        row = {"item": key, "case": "", "status": "", "point": None, "holds_at": 0, "n_points": 0, "range": "",
               "ours": "", "ours_at_point": "", "note": "", "reason": "", "evidence": ""}  # fmt: skip
        if key not in measured:
            if key not in NOTHING_PRINTED and key not in NOT_CHECKABLE:
                raise ScorecardError(f"scorecard item {key!r} has no claim")
            reasons = NOTHING_PRINTED if key in NOTHING_PRINTED else NOT_CHECKABLE
            row.update(status=NOT_REPRODUCIBLE if key in NOTHING_PRINTED else NOT_CHECKABLE_STATUS, reason=reasons[key])
            rows.append(row)
            continue
        claim, data, holds = measured[key]
        status, point, _ = judged[key]
        if status == GAP:  # report the point every item of the case shares
            point = int(np.flatnonzero(common[claim.case])[0])
        ns = _nest(data.iloc[0].to_dict())
        ranges = []
        for k in claim.shows:
            col = pd.to_numeric(data[k], errors="coerce")
            if claim.case is None:
                ranges.append(f"{k}: {_fmt(col.iloc[0])} (no gap input)")
            else:
                ranges.append(f"{k}: {_fmt(col.min())} to {_fmt(col.max())}")
        if claim.case is not None:
            ranges.append(f"holds at {int(holds.sum())} of {len(holds)} gap points")
        row.update(case=claim.case or "none", status=status, point=point, holds_at=int(holds.sum()),
                   n_points=len(holds), range="; ".join(ranges), evidence=claim.evidence,
                   ours=claim.ours.format(**ns) if claim.ours else _fmt(data[claim.holds].iloc[0], key),
                   ours_at_point="" if point is None else _ours_at(key, claim, data, point),
                   note=claim.note if status != MATCH else "")  # fmt: skip
        rows.append(row)
    return pd.DataFrame(rows)


def _ours_at(key: str, claim: Claim, data: pd.DataFrame, point: int) -> str:
    """What we find at one gap point (the reported point of a ``match under gap values``)."""
    if claim.ours:
        return claim.ours.format(**_nest(data.iloc[point].to_dict()))
    return _fmt(data[claim.holds].iloc[point], key)


def _fmt(x, key: str | None = None) -> str:
    """A value for the page: printed digits for a paper number, else 4 significant digits, no e-notation."""
    if isinstance(x, (bool, np.bool_)):
        return "holds" if x else "does not hold"
    x = float(x)
    if key in PAPER:
        return f"{x:.{PAPER[key][1] + 2}f}"
    if not np.isfinite(x):
        return "never"
    if x == 0:
        return "0"
    mag = abs(x)
    if 1e-3 <= mag < 1e3:
        return f"{x:.4g}"
    if 1e3 <= mag < 1e6:
        return f"{x:.0f}"
    e = int(np.floor(np.log10(mag)))
    sup = str.maketrans("-0123456789", "⁻⁰¹²³⁴⁵⁶⁷⁸⁹")
    return f"{x / 10**e:.3g} × 10{str(e).translate(sup)}"


class _Value(float):
    """A float whose format spec ``eng`` writes it as :func:`_fmt` does (no e-notation)."""

    def __format__(self, spec):
        return _fmt(float(self)) if spec == "eng" else super().__format__(spec)


class _Namespace(dict):
    """Format-string access ``{a.b:.3f}`` to flat ``"a.b"`` keys."""

    def __getattr__(self, name):
        try:
            return self[name]
        except KeyError:
            raise AttributeError(name) from None


def _nest(flat: dict) -> dict:
    out: dict = {}
    for key, val in flat.items():
        if isinstance(val, (float, np.floating)) and not isinstance(val, (bool, np.bool_)):
            val = _Value(val)
        head, _, tail = str(key).partition(".")
        if tail:
            node = out.setdefault(head, _Namespace())
            while "." in tail:
                h, _, tail = tail.partition(".")
                node = node.setdefault(h, _Namespace())
            node[tail] = val
        else:
            out[head] = val
    return out


def check(row: dict, card: pd.DataFrame | None = None, sweep: dict | None = None) -> None:
    """Raise :class:`ScorecardError` when a computed row contradicts the rule of its status.

    Parameters
    ----------
    row : dict or pandas.Series
        A row of :func:`judge_all`.
    card : pandas.DataFrame, optional
        All rows (for ``match under gap values``: the other items of its case must
        hold at its point).
    sweep : dict, optional
        ``{case: DataFrame}`` the rows were judged from (with ``card``).

    Raises
    ------
    ScorecardError
        With the item, its status and the rule it breaks.
    """
    r = dict(row)
    key, status = r["item"], r["status"]

    def fail(why):
        raise ScorecardError(f"scorecard item {key!r} ({status!r}): {why}")

    if status not in STATUSES:
        fail(f"unknown status; use one of {STATUSES}")
    if status in (NOT_REPRODUCIBLE, NOT_CHECKABLE_STATUS):
        if not r.get("reason"):
            fail("needs the reason")
        return
    if not r.get("evidence"):
        fail("needs an evidence label")
    if not r.get("range"):
        fail("needs its range over the gaps")
    n, k = int(r["n_points"]), int(r["holds_at"])
    if status == MATCH and k != n:
        fail(f"holds at {k} of {n} gap points: not a match")
    if status == GAP:
        if r.get("point") is None or not 0 < k < n:
            fail("needs the gap point that reproduces it (and must not hold everywhere)")
        if card is not None and sweep is not None:
            pt = int(r["point"])
            mates = card[(card.case == r["case"]) & card.status.isin(COUNTED_AS_MATCH)]
            for _, other in mates.iterrows():
                c = CLAIMS[other["item"]]
                if not holds_where(other["item"], c, sweep[r["case"]][c.holds].iloc[[pt]])[0]:
                    fail(f"{other['item']!r} does not hold at its point {pt}: the items of a case need one point")
    if status == IN_RANGE:
        claim = CLAIMS[key]
        if not claim.in_range:
            fail("needs a claim that says where it holds (Claim.in_range)")
        if not r.get("note") or not any(ch.isdigit() for ch in str(r.get("ours", ""))):
            fail("needs the explanation and the measured counterexample and search")
    if status in (DIFFERS, IN_RANGE):
        if not r.get("note"):
            fail("needs the explanation")
        if not any(ch.isdigit() for ch in str(r.get("ours", ""))):
            fail("needs computed evidence (a measurement), not just a label")


def check_coverage() -> None:
    """Raise :class:`ScorecardError` unless every table, figure and item is measured or classed once.

    Raises
    ------
    ScorecardError
        Naming the table, figure or item without a claim, or a claim for nothing the
        paper prints.
    """
    classed = set(CLAIMS) | set(NOTHING_PRINTED) | set(NOT_CHECKABLE)
    missing = [k for k in _items() if k not in classed]
    twice = [k for k in classed if sum(k in d for d in (CLAIMS, NOTHING_PRINTED, NOT_CHECKABLE)) > 1]
    extra = [k for k in classed if k not in ITEMS and k not in PAPER]
    sources = {src for _, src, _ in ITEMS.values()} | {src for *_, src in PAPER.values()}
    text = " ".join(sources)
    missing += [f"Table {n}" for n in TABLES if f"Table {n}" not in text]
    missing += [f"Fig. {n}" for n in FIGURES if not any(s == f"Fig. {n}" for s in sources)]
    if missing or extra or twice:
        raise ScorecardError(f"scorecard coverage: without a claim {missing}; claim for nothing {extra}; "
                             f"classed twice {twice}")  # fmt: skip


def _check_gap_free(sweep: dict) -> None:
    """The equilibrium claims (case None) rest on Table 2's glide not moving with the gaps."""
    df = sweep["baseline"]
    for k in PAPER:
        if k.startswith("table2."):
            if np.ptp(df[k].astype(float)) > 1e-9 * max(1.0, abs(float(df[k].iloc[0]))):
                raise ScorecardError(f"{k} moves with the gap inputs: the equilibrium claims are not gap-free")


def scorecard(labels: set[str] | None = None) -> pd.DataFrame:
    """One row per item: kind, source, claim, paper, ours, range, status, point, evidence, note.

    Parameters
    ----------
    labels : set of str, optional
        MyST labels of the book; evidence must be one of them.

    Returns
    -------
    pandas.DataFrame

    Raises
    ------
    ScorecardError
        For a status that breaks its rule, an item without a claim or an evidence
        label that is not in the book.
    """
    from .. import gaps

    check_coverage()
    sw, _ = _evidence()
    _check_gap_free(sw["cases"])
    card = judge_all()
    for _, r in card.iterrows():
        check(r, card, sw["cases"])
        if labels is not None and r["evidence"] and r["evidence"] not in labels:
            raise ScorecardError(f"scorecard item {r['item']!r}: evidence label {r['evidence']!r} is not in the book")
    kinds, sources, claims, papers, points = [], [], [], [], []
    for _, r in card.iterrows():
        key = r["item"]
        if key in PAPER:
            value, decimals, source = PAPER[key]
            kinds.append("number"), sources.append(source), claims.append(key), papers.append(f"{value:.{decimals}f}")
        else:
            kind, source, claim = ITEMS[key]
            kinds.append(kind), sources.append(source), claims.append(claim), papers.append(claim)
        if r["point"] is None or (isinstance(r["point"], float) and np.isnan(r["point"])):
            points.append("")
        else:
            row = gaps.gap_points(r["case"]).iloc[int(r["point"])]
            points.append(", ".join(f"{g.symbol} = {_fmt(row[g.name.split('.', 1)[1]])} {g.unit}".replace(" -", "")
                                    for g in gaps.gaps_of(r["case"])))  # fmt: skip
    card.insert(1, "kind", kinds)
    card.insert(2, "source", sources)
    card.insert(3, "paper", papers)
    card["point_values"] = points
    card["note"] = [n or rs for n, rs in zip(card.note, card.reason)]
    return card

