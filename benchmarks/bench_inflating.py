"""The inflating canopy on the compiled path (issue 36): every figure a ratio of two things timed in this run.

Run with ``.venv/bin/python benchmarks/bench_inflating.py [--quick]``.  Nothing here asserts.
Each pair is timed alternately in CPU time (the machine is shared) and the ratio is the median of
the per-round ratios.

1. The kernel's own cost: the baseline glide flown for 300 s by the inflating kernel with its
   growth long over (the same equations and the same steps as the rigid kernel's, through
   the registry's function pointer, with the schedule looked up at every evaluation) against
   the rigid kernel (inlined).
2. An opening: the baseline from line stretch at 50 m/s (t_f = 1.3 s) flown for 300 s by the
   inflating kernel, against the rigid kernel from the same start, open at once: what the
   opening's fast transient costs in steps and time.
"""

from __future__ import annotations

import statistics
import sys
import time

import numpy as np


def _alternate(fa, fb, rounds: int) -> tuple[float, float, float]:
    fa(), fb()  # compiled or loaded
    ta, tb = [], []
    for _ in range(rounds):
        t0 = time.process_time()
        fa()
        ta.append(time.process_time() - t0)
        t0 = time.process_time()
        fb()
        tb.append(time.process_time() - t0)
    return statistics.median(a / b for a, b in zip(ta, tb)), statistics.median(ta), statistics.median(tb)


def main(quick: bool = False) -> None:
    from parachute.integrate import fast
    from parachute.systems.inflating import InflatingModel, InflatingParachute
    from parachute.systems.presets import get_preset
    from parachute.systems.rigid import RigidModel

    rounds = 5 if quick else 15
    base = get_preset("baseline").params
    infl = InflatingModel(InflatingParachute.from_rigid(base, fill_time=1.3))
    rigid = RigidModel(base)
    pi, api, epi = infl.pack()
    pr, apr, epr = rigid.pack()
    glide = rigid.initial_state({"equilibrium": True, "h": 5000.0})
    open_glide = np.append(glide, 1e3)  # the clock long past the fill
    stretch = glide.copy()
    stretch[:3] *= 50.0 / np.linalg.norm(glide[:3])

    def run(y0, p, ap, ep):
        return lambda: fast.solve_one(y0, p, ap, ep, 300.0, 0.05)

    for what, (a, b) in {
        "inflating kernel past the fill / rigid kernel, 300 s glide": (run(open_glide, pi, api, epi),
                                                                      run(glide, pr, apr, epr)),
        "opening from line stretch at 50 m/s / rigid from the same start": (run(np.append(stretch, 0.0), pi, api, epi),
                                                                            run(stretch, pr, apr, epr)),
    }.items():  # fmt: skip
        ratio, ta, tb = _alternate(a, b, rounds)
        steps = len(a()[2]), len(b()[2])
        print(f"{what:<66} {ta * 1e3:8.2f} ms / {tb * 1e3:8.2f} ms {ratio:6.2f} x   steps {steps[0]} / {steps[1]}")


if __name__ == "__main__":
    main(quick="--quick" in sys.argv)
