"""The scorecard's statuses obey their rules, and every item of the paper has one."""

from dataclasses import replace
from pathlib import Path

import pytest

from parachute import scorecard as S
from parachute.paper import FIGURES, ITEMS, PAPER, TABLES

ROOT = Path(__file__).resolve().parents[1]


def book_labels() -> set[str]:
    return S.book_labels(ROOT)


def test_every_table_figure_and_item_has_one_status():
    S.check_coverage()
    sources = {src for _, src, _ in ITEMS.values()}
    assert {f"Fig. {n}" for n in FIGURES} <= sources
    assert {f"Table {n}" for n in TABLES} <= sources
    assert all(v.status in S.STATUSES for v in S.VERDICTS.values())


def test_coverage_fails_for_an_item_without_status(monkeypatch):
    verdicts = dict(S.VERDICTS)
    del verdicts["fig13"]
    monkeypatch.setattr(S, "VERDICTS", verdicts)
    with pytest.raises(S.ScorecardError, match="fig13"):
        S.check_coverage()


def test_every_evidence_label_exists_in_the_book():
    labels = book_labels()
    missing = {k: v.evidence for k, v in S.VERDICTS.items() if v.evidence and v.evidence not in labels}
    assert not missing


# ---- each rule, broken on purpose: the check must raise
MEAS = {"x.ok": True, "x.bad": False}


@pytest.mark.parametrize(
    "key, verdict, why",
    [
        ("fig08", S.Verdict("matched", "large", check="x.ok"), "unknown status"),
        ("fig13", S.Verdict("not reproducible"), "reason"),
        ("fig08", S.Verdict("match", "", check="x.ok"), "evidence"),
        ("fig04", S.Verdict("differs, explained", "fig4-range"), "note"),
        ("fig04", S.Verdict("differs, explained", "", note="why"), "evidence"),
        ("fig08", S.Verdict("match", "large"), "needs a check"),
        ("fig08", S.Verdict("match", "large", check="x.bad"), "not True"),
        ("fig06", S.Verdict("match under gap values", "large", check="x.ok"), "gap inputs"),
    ],
)
def test_a_status_that_breaks_its_rule_raises(key, verdict, why):
    with pytest.raises(S.ScorecardError, match=why):
        S.check(key, verdict, MEAS)


def test_a_number_that_does_not_round_to_the_print_is_not_a_match():
    value, decimals, _ = PAPER["table2.eaton.V"]
    ok = {"table2.eaton.V": value + 0.4 * 10**-decimals}
    S.check("table2.eaton.V", S.Verdict("match", "table2"), ok)
    bad = {"table2.eaton.V": value + 0.6 * 10**-decimals}
    with pytest.raises(S.ScorecardError, match="does not round"):
        S.check("table2.eaton.V", S.Verdict("match", "table2"), bad)


def test_gap_values_need_a_range_that_holds_the_print():
    v = S.Verdict("match under gap values", "sensitivity-gaps", gap="I_yy")
    with pytest.raises(S.ScorecardError, match="no range"):
        S.check("sec4.cn_alpha_min", v, {"sec4.cn_alpha_min": 0.0122})
    with pytest.raises(S.ScorecardError, match="outside the range"):
        S.check("sec4.cn_alpha_min", v, {"sec4.cn_alpha_min": S._Range(0.0128, 0.0126, 0.0130)})
    S.check("sec4.cn_alpha_min", v, {"sec4.cn_alpha_min": S._Range(0.0122, 0.0101, 0.0145)})
    # a result that moves past its printed digits with the gaps cannot be a plain match
    with pytest.raises(S.ScorecardError, match="moves with the gaps"):
        S.check("sec4.cn_alpha_min", replace(v, status="match"), {"sec4.cn_alpha_min": S._Range(0.0122, 0.0101, 0.0145)})


def test_evidence_must_be_a_label_of_the_book():
    with pytest.raises(S.ScorecardError, match="not a label"):
        S.check("fig08", S.Verdict("match", "no-such-label", check="x.ok"), MEAS, labels={"large"})


@pytest.mark.slow
def test_the_scorecard_builds_and_counts_every_status():
    card = S.scorecard(labels=book_labels())
    assert len(card) == len(PAPER) + len(ITEMS)
    counts = S.status_counts(card)
    assert counts.sum() == len(card) and list(counts.index) == list(S.STATUSES)
    assert (counts > 0).all()
    # every differs has its note, every not-reproducible its reason
    assert card[card.status.isin(["differs, explained", "not reproducible"])].note.str.len().min() > 0


@pytest.mark.slow
def test_mars_ensemble_claim_is_robust():
    """Fig. 17: Omega higher with apparent inertia in every paired run of the seeded ensemble."""
    ens = S.mars_ensemble()
    assert (ens["with"] > ens["without"]).all()
    assert ens["with"].median() > 2 * ens["without"].median()
    assert S.mars_ensemble().equals(ens)  # seeded: same numbers
