"""Benchmark (not a test): the elastic riser's cost against the rigid axial opening, in one run.

Run with ``.venv/bin/python benchmarks/bench_opening.py [REPEATS]``.

The same opening (the baseline's canopy as ``parachute open --speed 50 --fill-constant 10``
flies it: apparent mass and gravity on, 1.95 s) integrated with the rigid riser
(:func:`parachute.analysis.opening.opening_load`, DOP853, one state) and with elastic risers of
increasing stiffness (:func:`parachute.analysis.opening.elastic_opening`, Radau with the
analytic Jacobian, seven states), each the best of REPEATS (default 3) in one process, and
given as a ratio to the rigid run.  The elastic run's cost grows with k: its output must
sample the riser's period, which shrinks as k^(-1/2), and so must the solver's steps.  Radau
with a finite-difference Jacobian is timed once beside it, for the Jacobian's worth.  Nothing
here asserts.
"""

from __future__ import annotations

import sys
import time


def _best(fn, repeats: int):
    times, out = [], None
    for _ in range(repeats):
        t0 = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t0)
    return min(times), out


def main(repeats: int = 3) -> None:
    import math

    from parachute.analysis.opening import Inflation, Riser, elastic_opening, opening_load
    from parachute.cli.opening import opening_inputs

    inp = opening_inputs("baseline")
    speed, n_fill, mc = 50.0, 10.0, 5.0
    infl = Inflation.from_fill_constant(inp["drag_area"], n_fill, inp["diameter"], speed,
                                        full_apparent_mass=inp["full_apparent_mass"])
    gamma = math.radians(inp["flight_path_angle_deg"])
    duration = 1.5 * infl.fill_time
    common = dict(gravity=inp["gravity"], flight_path_angle=gamma, duration=duration)
    t_rigid, rigid = _best(lambda: opening_load(inp["mass"], speed, infl, inp["density"], **common), repeats)
    nfev = sum(s.nfev for s in rigid.solutions)
    print(f"rigid riser (DOP853): {t_rigid * 1e3:.1f} ms, {nfev} evaluations, peak {rigid.peak_force:.1f} N")
    for k in (1e4, 1e5, 1e6, 1e7):
        r = Riser(k, mc, 0.05)
        t_el, el = _best(lambda: elastic_opening(inp["mass"] - mc, speed, infl, inp["density"], r, **common),
                         repeats)
        nfev = sum(s.nfev for s in el.solutions)
        njev = sum(s.njev for s in el.solutions)
        print(f"elastic k = {k:.0e} N/m (period {el.period * 1e3:.2f} ms, {el.time.size} samples): "
              f"{t_el * 1e3:.0f} ms = {t_el / t_rigid:.0f}x the rigid run, {nfev} evaluations, {njev} Jacobians, "
              f"peak {el.peak_force:.1f} N")
    # the analytic Jacobian's worth: the same run with solve_ivp's finite differences
    r = Riser(1e6, mc, 0.05)
    t_an, _ = _best(lambda: elastic_opening(inp["mass"] - mc, speed, infl, inp["density"], r, **common), repeats)
    t_fd, _ = _best(lambda: elastic_opening(inp["mass"] - mc, speed, infl, inp["density"], r, jacobian=False,
                                            **common), repeats)
    print(f"k = 1e6 N/m, Radau: analytic Jacobian {t_an * 1e3:.0f} ms, finite differences {t_fd * 1e3:.0f} ms "
          f"({t_fd / t_an:.2f}x)")


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 3)
