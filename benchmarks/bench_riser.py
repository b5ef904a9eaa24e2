"""The elastic riser on the compiled path (issue 36): a riser run against a rigid run, per run.

Run with ``.venv/bin/python benchmarks/bench_riser.py [--quick]``.  Nothing here asserts.  Each
pair is timed alternately (one thread, interleaved rounds) and the ratio is the median of the
per-round ratios (the machine is shared: alternating cancels slow drifts of the load).

The rigid run is the ``mars-ringsail`` preset (6-DoF, the kernel inlined); the riser runs fly
the same system, start and environment with the payload on the elastic riser
(``mars-ringsail-riser``: k = 1e6 N/m, 5 % axial damping, a 5 % confluence damper), to the
ground (about 60 s), rtol = atol = 1e-8, RK45 through the registered kernel's function pointer.
The issue's target is at most 5 x a rigid run.  Also printed: the same riser without the
confluence damper, and a softer riser (k = 2e4 N/m) with a heavy one, which show what sets
the riser run's steps (the canopy's swing about the confluence, not the riser's stiffness).

``--scipy`` (not run by ``make bench``: about a minute) counts the steps of scipy's RK45, DOP853
and Radau (implicit, order 5, the whole Jacobian) on the reference right-hand sides of both
presets at the same tolerances, and Radau's steps per time window of the riser run: what an
ideal stiff step could save, and where the steps go (the snatch's ringing in the first seconds).
"""

from __future__ import annotations

import dataclasses
import statistics
import sys
import time


def _alternate(fa, fb, rounds: int) -> tuple[float, float, float]:
    """Median per-round ratio t_a / t_b and the two median times [s]."""
    fa(), fb()  # compiled or loaded
    ta, tb = [], []
    for _ in range(rounds):
        t0 = time.perf_counter()
        fa()
        ta.append(time.perf_counter() - t0)
        t0 = time.perf_counter()
        fb()
        tb.append(time.perf_counter() - t0)
    return statistics.median(a / b for a, b in zip(ta, tb)), statistics.median(ta), statistics.median(tb)


def _run(preset, params):
    from parachute.integrate import fast

    model = preset.model(params, None, preset.environment(params))
    y0 = model.initial_state(preset.initial)
    p, ap, ep = model.pack()
    return lambda: fast.solve_one(y0, p, ap, ep, 400.0, 0.05, max_steps=fast.MAX_STEPS)


def main() -> None:
    from parachute.systems.presets import get_preset

    rounds = 3 if "--quick" in sys.argv else 7
    rigid_preset, riser_preset = get_preset("mars-ringsail"), get_preset("mars-ringsail-riser")
    rigid = _run(rigid_preset, rigid_preset.params)
    base = riser_preset.params
    cases = [
        ("mars-ringsail-riser (k 1e6 N/m, confluence damper 300 N m s/rad)", base),
        ("  the same without the confluence damper", dataclasses.replace(base, confluence_damping=0.0)),
        ("  k 2e4 N/m, confluence damper 3000 N m s/rad", dataclasses.replace(base, riser_stiffness=2e4,
                                                                             confluence_damping=3000.0)),
    ]  # fmt: skip
    n_rigid = len(rigid()[2])
    print(f"{'figure':<70} {'steps':>14} {'ratio':>9}")
    print(f"{'one rigid Mars run (6-DoF), compiled, to the ground':<70} {n_rigid:>14}")
    for label, params in cases:
        fly = _run(riser_preset, params)
        r, t_riser, t_rigid = _alternate(fly, rigid, rounds)
        steps = len(fly()[2])
        print(f"{label:<70} {f'{steps} ({steps / n_rigid:.1f} x)':>14} {r:7.2f} x   per run, target <= 5 x")


def scipy_steps() -> None:
    import numpy as np
    from scipy.integrate import solve_ivp

    from parachute.systems.presets import get_preset

    def ground(t, x):
        return x[11]

    ground.terminal = True
    for name in ("mars-ringsail", "mars-ringsail-riser"):
        pr = get_preset(name)
        m = pr.model(pr.params, None, pr.environment(pr.params))
        y0 = m.initial_state(pr.initial)
        for method in ("RK45", "DOP853", "Radau"):
            sol = solve_ivp(m.rhs, (0.0, 400.0), y0, method=method, rtol=1e-8, atol=1e-8, events=ground)
            print(f"{name:<22} scipy {method:<7} {len(sol.t) - 1:>7} steps to t = {sol.t[-1]:.2f} s")
            if method == "Radau" and name.endswith("riser"):
                edges = [0, 1, 2, 5, 10, 20, 40, 60]
                counts = np.histogram(sol.t[1:], bins=edges)[0]
                print("  its steps in the windows " + ", ".join(f"{a}-{b} s: {c}" for a, b, c in
                                                              zip(edges, edges[1:], counts)))  # fmt: skip


if __name__ == "__main__":
    main()
    if "--scipy" in sys.argv:
        scipy_steps()
