"""The compiled path's options and codes: numba's flags, status and reason codes, methods.

Bound again, with their doc-comments, by :mod:`parachute.integrate.fast`, where they are
documented.
"""

from __future__ import annotations

import os

import numpy as np

from ...core import kernel

try:
    import numba as nb
except ImportError:  # pragma: no cover - optional extra
    nb = None

__all__ = [
    "nb", "FASTMATH", "JIT", "INLINE", "SUMMARY_FIELDS", "STATUS_OK", "STATUS_STEP_COLLAPSE", "STATUS_NONFINITE",
    "STATUS_BUFFER_FULL", "STATUS_STEP_BUDGET", "STATUS_STOPPED", "MAX_STEPS", "STATUS_MESSAGES",
    "REASON_DURATION", "REASON_GROUND", "STIFF_STEP_BELOW", "METHODS", "available", "control_vector",
]  # fmt: skip

#: numba options of every compiled function.  ``PARACHUTE_NUMBA_FASTMATH=1`` (used only by
#: ``make test-portability``, with its own ``NUMBA_CACHE_DIR``, since numba's cache index
#: does not key on these flags) turns on the LLVM flags that change rounding: contraction
#: into fused multiply-adds, reassociation, reciprocal and approximate functions, and
#: signed zeros.  ``nnan``/``ninf`` stay off: they change meaning, not rounding (the
#: integrator must still see a non-finite derivative).  Tests that compare two numerical
#: paths must pass under either setting.
FASTMATH = {"contract", "reassoc", "arcp", "afn", "nsz"} if os.environ.get("PARACHUTE_NUMBA_FASTMATH") == "1" else False
JIT = {"cache": True, "fastmath": FASTMATH}
#: The options of the integrator's parts that its loop inlines (numba IR inlining), those it
#: calls at every step: the step functions, the step-size factor, the dense output, the
#: samples and the ground event.  Called as separate functions they made the loop 8-18 %
#: slower (each call passes a dozen arrays; ``benchmarks/bench_split.py``); the parts called
#: once a run (the initial step, the last sample) stay calls: inlining them too cost 1.35-1.6x
#: the cold compile for no measured speed.
INLINE = dict(JIT, inline="always")

#: Columns of the per-run summary array returned by ``solve_many``.
SUMMARY_FIELDS = kernel.SUMMARY_FIELDS

STATUS_OK = 0
STATUS_STEP_COLLAPSE = -1
STATUS_NONFINITE = -2
STATUS_BUFFER_FULL = -3
STATUS_STEP_BUDGET = -4
STATUS_STOPPED = -5
#: Accepted steps one compiled run may take (the longest preset descent, the baseline from
#: 1 km on the two-body model, takes about 2,700): past it the run is a runaway or a stiff
#: problem for an explicit scheme and ends with ``STATUS_STEP_BUDGET``.
MAX_STEPS = 200_000
STATUS_MESSAGES = {
    STATUS_OK: "ok",
    STATUS_STEP_COLLAPSE: "the step size fell below the spacing of floating-point numbers",
    STATUS_NONFINITE: "the state derivative stopped being finite",
    STATUS_BUFFER_FULL: "the output buffer is full",
    STATUS_STEP_BUDGET: f"more than {MAX_STEPS:,} steps (a stiff or runaway run for the explicit RK45 scheme)",
    STATUS_STOPPED: "stopped before its end (interrupted)",
}
REASON_DURATION = 0
REASON_GROUND = 1

#: A run takes the stiff step when 3.3 / (D_j tr C) -- RK45's stability bound on the step
#: for the joint damper's fastest mode -- is below this step [s] (a measured crossover).
STIFF_STEP_BELOW = 2e-3
#: ``solve_one``'s ``method``: choose by ``STIFF_STEP_BELOW``, RK45, or ROS34PW2.
METHODS = {"auto": -1.0, "RK45": 0.0, "ROS34PW2": 1.0}


def available() -> bool:
    """True when numba is installed.

    Returns
    -------
    bool
    """
    return nb is not None


def control_vector(step_budget, method) -> np.ndarray:
    """The compiled runs' ``control`` vector: [stop, step budget, method].

    Parameters
    ----------
    step_budget : int
        Most accepted steps a run may take.
    method : {"auto", "RK45", "ROS34PW2"}
        The step (:data:`METHODS`).

    Returns
    -------
    numpy.ndarray, shape (3,)
        Every run reads it at each step: another thread stops the runs by setting ``[0]``.

    Raises
    ------
    ValueError
        For an unknown method.
    """
    if method not in METHODS:
        raise ValueError(f"method must be one of {', '.join(METHODS)}, got {method!r}")
    return np.array([0.0, float(step_budget), METHODS[method]])
