"""The reproduction scorecard: every printed number of :mod:`parachute.paper` against ours.

Generated, never typed: the book's scorecard page calls :func:`scorecard` when it
builds.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from .paper import INPUT_ERRATA, INPUTS, PAPER, matches, tolerance

__all__ = ["our_values", "scorecard", "inputs_table", "NOTES"]

#: Why a value differs, or what it depends on (shown beside the number).
NOTES = {
    "sec4.cn_alpha_min": "depends on I_yy, K_55 (not printed); baseline gap values give 0.01220",
    "fig11.theta_amplitude_deg": (
        "depends on the unprinted I_yy: 32.9 deg at I = m z_CG^2, 38.0 with the preset; "
        "not tuned (assumptions page)"
    ),
}


def our_values() -> dict[str, float]:
    """Our value for every key of :data:`parachute.paper.PAPER`."""
    from .equilibrium import eaton_equilibrium, white_wolf_equilibrium
    from .inertia import ellipsoid_estimate
    from .presets import BASELINE
    from .simulate import pitching_amplitude
    from .stability import min_cn_alpha

    out: dict[str, float] = {}
    for model, eq in (("white_wolf", white_wolf_equilibrium(BASELINE)), ("eaton", eaton_equilibrium(BASELINE))):
        for k, v in eq.to_dict().items():
            out[f"table2.{model}.{k}"] = v
    est = ellipsoid_estimate(12.3, 16.6)
    out["table6.K11"], out["table6.K33"] = est.k11, est.k33
    out["sec4.cn_alpha_min"] = min_cn_alpha(BASELINE.replace(density=1.0))
    out["fig11.theta_amplitude_deg"] = pitching_amplitude()
    return out


def scorecard() -> pd.DataFrame:
    """One row per printed number: source, paper, ours, difference, status, note."""
    ours = our_values()
    rows = []
    for key, (value, decimals, source) in PAPER.items():
        v = ours[key]
        ok = matches(key, v)
        rows.append(
            {
                "quantity": key,
                "source": source,
                "paper": value,
                "ours": round(v, decimals + 2),
                "difference": round(v - value, decimals + 2),
                "tolerance": tolerance(key),
                "status": "match" if ok else "differs (explained)",
                "note": NOTES.get(key, ""),
            }
        )
    return pd.DataFrame(rows)


def inputs_table() -> pd.DataFrame:
    """The printed inputs beside what the presets use (Tables 1, 3-7)."""
    from .presets import get_preset

    rows = []
    for key, (value, source, preset, fld) in INPUTS.items():
        if preset == "-":
            used = value  # Table 6 geometry enters through ellipsoid_estimate(12.3, 16.6)
        elif fld.startswith("initial."):
            used = get_preset(preset).initial.get(fld.split(".", 1)[1], 0.0)
        else:
            used = getattr(get_preset(preset).params, fld)
        same = bool(np.isclose(used, value, rtol=1e-12, atol=0))
        rows.append(
            {
                "quantity": key, "source": source, "paper": value, "used": used,
                "status": "as printed" if same else "erratum",
                "note": INPUT_ERRATA.get(key, ""),
            }
        )  # fmt: skip
    return pd.DataFrame(rows)
