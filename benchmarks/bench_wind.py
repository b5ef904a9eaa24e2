"""Benchmark (not a test): the compiled 6-DoF path in a wind against still air, per accepted step.

Run with ``.venv/bin/python benchmarks/bench_wind.py [ROUNDS]``.

A still-air run packs the six environment numbers and flies :func:`parachute.core.kernel.rhs`
exactly as before the wind existed; a windy one carries the wind block and flies
:func:`parachute.core.kernel.rhs_wind` (the calm equations at the air-relative velocity and
the wind's rates).  The baseline from its glide (q + 0.1 rad/s), 60 s, in still air and in a
shear (2 -> 12 m/s north, 0 -> -3 m/s east over 2 km, the start drifting with it), the two
interleaved over ROUNDS (default 7) and the best of each kept.  A shear changes the motion
(its step count too), so the figure is the time per accepted step.  Nothing here asserts.
"""

from __future__ import annotations

import sys
import time

import numpy as np


def main(rounds: int = 7) -> None:
    from parachute.integrate import fast
    from parachute.integrate.simulate import drifting_start, preset_model
    from parachute.model.environment import Wind
    from parachute.systems.presets import get_preset

    pr = get_preset("baseline")
    m = preset_model(pr)
    p, ap, ep = m.pack()
    x0 = m.initial_state(pr.initial, {"q": 0.1})
    wind = Wind((0.0, 2000.0), (2.0, 12.0), (0.0, -3.0))
    cases = {"still air": (ep, x0), "shear": (np.concatenate([ep, wind.packed()]), drifting_start(x0, wind))}
    for e, x in cases.values():
        fast.solve_one(x, p, ap, e, 1.0, 0.5)  # compile or load the cache
    best = {k: np.inf for k in cases}
    steps = {}
    for _ in range(rounds):
        for name, (e, x) in cases.items():
            t0 = time.perf_counter()
            out = fast.solve_one(x, p, ap, e, 60.0, 0.5)
            per = (time.perf_counter() - t0) / len(out[2])
            best[name], steps[name] = min(best[name], per), len(out[2])
    for name in cases:
        print(f"{name}: {steps[name]} accepted steps, {1e6 * best[name]:.2f} us per step")
    print(f"a step in the shear costs {best['shear'] / best['still air']:.2f} x a still-air step")


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 7)
