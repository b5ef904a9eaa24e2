"""The ``parachute open`` subcommand (an edge over :mod:`parachute.analysis.opening`).

``parachute open --speed V_s --fill-constant N [--preset NAME] [--altitude H] [--exponent n]
[--apparent-mass on|off] [--reef RATIO@TIME[:FILL],...] [--final-fill SECONDS]
[--gravity G|off] [--path-angle DEG] [--duration SECONDS] [--riser-stiffness N/m --canopy-mass KG
[--riser-damping-ratio Z] [--output-step SECONDS]] [--plot FILE.png] [--out FILE.csv|.parquet] [--json]``
integrates the axial opening of the preset's canopy from
line stretch (Eqs. 1-2 of :mod:`parachute.analysis.opening`) and prints the peak riser load
[N], its time [s], the opening-load factor X = F_max / (½ ρ V_s² CdS_0) [-], the ballistic mass
ratio A [-] beside Pflanz's X_1(A, n), and the peak of each reefing stage.  With
``--riser-stiffness`` the riser is elastic (:mod:`parachute.analysis.opening.riser`): the
payload, ``params.mass`` less ``--canopy-mass``, and the canopy are two masses joined by a
tension-only spring-damper, and the peak is the riser's tension, snatch and ringing included,
beside the rigid riser's pull on the payload (the snatch factor is their ratio).

Where each input comes from (:func:`opening_inputs`):

* m, the mass that decelerates: ``params.mass`` (the whole system; Eq. 1 neglects the
  canopy's own mass, so all of it is treated as payload);
* D_0 in t_f = n_fill D_0 / V_s: ``params.diameter``, the *projected* diameter D_P (a preset
  holds no nominal diameter; a fill constant defined on another diameter must be scaled by
  the user);
* CdS_0, the fully open drag area: ``params.ct_trim`` × π D² / 4 (D = ``params.diameter``), the
  tangential coefficient at trim times the reference area; at trim C_N = 0, so the whole
  aerodynamic force is this axial one, along the riser;
* ρ and g: the preset's atmosphere and gravity at ``--altitude``; without it,
  ``params.density`` and ``params.gravity`` (the values the analyses use; ``--set`` changes
  them);
* γ, the path's inclination below the horizontal: that of the preset's start state (its
  glide where it starts on one, its explicit start velocity otherwise), flown as one rigid body;
* m_a0, the apparent mass of the open canopy: A_33 = k π ρ K_33 D_P³ / 6 of
  :func:`parachute.model.inertia.apparent_terms` at that ρ, the *axial* apparent mass (the
  canopy opens along its symmetry axis, body z; A_11 is the one across it), grown as
  m_a0 (CdS/CdS_0)^(3/2) (the module's default law).

The fill constant has no default: no table of fill constants is included (no readable copy of
Knacke's was found), so the user states the canopy's.  A reefing stage ``RATIO@TIME`` grows to
RATIO CdS_0 and is disreefed TIME s after line stretch; its fill time is, unless ``:FILL``
gives it, the share of the unreefed fill time t_f that the power law takes between the two
ratios, (r_i^(1/n) − r_(i−1)^(1/n)) t_f, and the final fill (1 − r_last^(1/n)) t_f, so that the
fill times add up to t_f (for n = 1 each stage grows at the unreefed rate).

Every input is checked before any work: a bad one exits with status 2 and a message naming
the flag and the value, and nothing is written.
"""

from __future__ import annotations

from . import inputs as _inputs
from .command import cmd_open, preset_opening, register
from .inputs import OpeningFailed, opening_inputs, parse_reef, parse_spread, spread_ranges

__all__ = [
    "register", "cmd_open", "preset_opening", "opening_inputs", "parse_reef", "OpeningFailed", "MASS_EXPONENT",
    "SOURCES", "DEFAULT_SPREAD", "parse_spread", "spread_ranges",
]

# the parts' data, bound here with their doc-comments (autodoc documents them on this page)
#: The default ranges of ``--draws``, as factors on the run's own value: stated assumptions, not
#: measured spreads (no source gives them for a preset's canopy); ``--spread`` replaces them.
DEFAULT_SPREAD = _inputs.DEFAULT_SPREAD
#: k of the apparent-mass law m_a = m_a0 (CdS / CdS_0)^k used by the command (the module's default).
MASS_EXPONENT = _inputs.MASS_EXPONENT
#: Where each input of the opening comes from, for the help and the chapter.
SOURCES = _inputs.SOURCES
