"""Nonlinear 6-DoF simulation (Sections IV and V): ``simulate``, starts and summaries.

The paper's own runs (Figs. 8-12, 14-17, Table 3) are in :mod:`parachute.repro.runs`.

Integration uses ``scipy.integrate.solve_ivp`` with the 8th-order Dormand-Prince
method ``DOP853`` (smooth right-hand side, tight tolerances) and defaults
rtol = 1e-9, atol = 1e-9; output is taken from the dense interpolant every ``dt``.
A terminal event stops a run when the altitude reaches the ground (h = 0).
Attitude is integrated as the 3-2-1 Euler angles of :mod:`parachute.model.dynamics`,
the convention whose linearization is the paper's Eqs. (38)-(40); the runs here
stay far from θ = ±90°.

Two parts: :mod:`parachute.integrate.simulate.core` (``simulate``, the trajectory, its
summary and the run's guards) and :mod:`parachute.integrate.simulate.starts` (a preset's
model and start, Section IV's cases).  Every name imports from here, as it did when they
were one module.
"""

from __future__ import annotations

from . import core as _core
from . import starts as _starts
from .core import (
    IntegrationError, Trajectory, check_keywords, sample_times, simulate, stiffness_note, summarize,
)  # fmt: skip
from .starts import (
    drifting_start, equilibrium_start, initial_state, limit_cycle_amplitude, pitching_amplitude, preset_model, run_preset,
    section4_start,
)  # fmt: skip

__all__ = [
    "Trajectory",
    "IntegrationError",
    "stiffness_note",
    "check_keywords",
    "simulate",
    "initial_state",
    "DISTURBANCES",
    "run_preset",
    "preset_model",
    "pitching_amplitude",
    "PITCHING_CASES",
    "section4_start",
    "limit_cycle_amplitude",
    "LIMIT_CYCLE_DURATION",
    "LIMIT_CYCLE_SETTLE",
    "equilibrium_start",
    "drifting_start",
    "SECTION4_DENSITY",
    "sample_times",
    "summarize",
    "OUTPUT_COLUMNS",
    "PAYLOAD_COLUMNS",
    "SUMMARY_COLUMNS",
    "MAX_SAMPLES",
    "MAX_DURATION",
]

# the parts' data, bound here with their doc-comments (autodoc documents them on this page)
#: Names accepted by ``--disturb`` and :func:`initial_state`, with their units
#: (:data:`parachute.model.dynamics.DISTURBANCES`).
DISTURBANCES = _core.DISTURBANCES
#: Columns of :meth:`Trajectory.to_frame`, in order: time ``t`` [s], altitude ``h`` [m],
#: speed ``V`` [m/s], body velocity ``u v w`` [m/s] and rates ``p q r`` [rad/s] (canopy
#: axes), the 3-2-1 Euler angles, total angle of attack, cone angle [deg], Ω [deg/s]
#: and the NED position ``north east`` of O [m].
OUTPUT_COLUMNS = _core.OUTPUT_COLUMNS
#: Columns a two-body run adds to :meth:`Trajectory.to_frame` after :data:`OUTPUT_COLUMNS`
#: (:data:`parachute.systems.twobody.PAYLOAD_COLUMNS`: the payload's rates and attitude, the joint's
#: swing, the confluence and the payload's centre).
PAYLOAD_COLUMNS = _core.PAYLOAD_COLUMNS
#: The cap of a run "until the ground" [s]: ten times the longest preset descent
#: (the baseline from 1 km, 137 s; Mars with and without apparent inertia, 60-62 s).
MAX_DURATION = _core.MAX_DURATION
#: Right-hand-side evaluations one reference run may use (the longest paper run needs
#: about 1 % of it); past it the run is a runaway and stops with IntegrationError.
MAX_EVALUATIONS = _core.MAX_EVALUATIONS
#: Most output samples one run may hold (12 states + time, 8 bytes each: about 1 GiB).
MAX_SAMPLES = _core.MAX_SAMPLES
#: Columns of :func:`summarize`, of ensemble summaries and of ``parachute simulate``.
SUMMARY_COLUMNS = _core.SUMMARY_COLUMNS
#: Section IV: the baseline at a constant density of 1 kg/m^3.
SECTION4_DENSITY = _starts.SECTION4_DENSITY
#: Figs. 8-11 of Section IV, by the paper's figure key: (θ' [deg], C_Nα [1/deg]) of each
#: pitching run, from the glide at ρ = 1 kg/m^3 (:func:`section4_start`).
PITCHING_CASES = _starts.PITCHING_CASES
#: Fig. 11's limit cycle: the run's length [s].
LIMIT_CYCLE_DURATION = _starts.LIMIT_CYCLE_DURATION
#: Fig. 11's limit cycle: the time after which its amplitude is measured [s].
LIMIT_CYCLE_SETTLE = _starts.LIMIT_CYCLE_SETTLE
