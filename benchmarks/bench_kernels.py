"""The compiled kernels (issues 21 and 27): every figure a ratio of two things timed in this run.

Run with ``.venv/bin/python benchmarks/bench_kernels.py [--quick]``.  Nothing here asserts.
Each pair is timed alternately, one thread, and the ratio is the median of the per-round
ratios (the machine is shared: alternating cancels slow drifts of the load).

1. The 6-DoF Mars ensemble with the built-in kernel inlined (what :mod:`parachute.integrate.fast`
   does) against the same kernel through the registry's function pointer (what a
   registered third kernel gets): why the two built-in kernels are called directly.
2. One evaluation of :func:`parachute.core.kernel9.accelerations` (the structured solve) against
   the dense 9x9 elimination it replaced (:func:`parachute.core.kernel9.system` and
   :func:`parachute.core.kernel9.solve`), and against one 6-DoF evaluation.
3. A two-body Mars run at a 5 % damper against a rigid Mars run, compiled, per run
   (issue 27's target: at most 5x), with the ratio of their accepted steps.
4. Stiff joint dampers: a two-body Mars run at ``joint_damping`` 1e8 (``auto`` takes the
   ROS34PW2 step) against a rigid run, and the sweep over the damping that sets
   :data:`parachute.integrate.fast.STIFF_STEP_BELOW` (one run each way, RK45 against ROS34PW2).
"""

from __future__ import annotations

import statistics
import sys
import time

import numpy as np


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


def _line(what: str, value: str, ratio: float | None, target: str = "") -> None:
    r = "" if ratio is None else f"{ratio:7.2f} x"
    print(f"{what:<62} {value:>14} {r:>10}   {target}")


def _rows(name: str, n: int, **fixed):
    from parachute.studies import ensemble

    d = ensemble.draw(name, n, seed=3)
    for k, v in fixed.items():
        d[k] = v
    return tuple(np.ascontiguousarray(a, float) for a in ensemble.pack_runs(d, name)[:4])


def _fly(rhs, rows, duration=400.0, dt=0.05, method="auto"):
    from parachute.integrate import fast
    from parachute.integrate.fast import _driver, _kernels, _options

    y0s, ps, aps, eps = rows
    out = np.empty((len(y0s), len(fast.SUMMARY_FIELDS)))
    control = _options.control_vector(fast.MAX_STEPS, method)
    sp = _kernels.stiff_part(float(ps[0, 0]))  # the kernel's registered stiff part
    return lambda: _driver.many(rhs, y0s, ps, aps, eps, sp, duration, dt, 1e-8, 1e-8, True, out, control)


def function_pointer(n: int, rounds: int) -> None:
    from parachute.integrate import fast

    rows = _rows("mars-ringsail", n)
    r, t_in, _ = _alternate(_fly(None, rows), _fly(fast.compiled_rhs(rows[1][0, 0]), rows), rounds)
    _line(f"{n} Mars runs (6-DoF), kernel inlined", f"{n / t_in:.0f} run/s", 1.0)
    _line("  the same kernel through the registry's function pointer", "", 1.0 / r, "(why the built-ins inline)")


def structured_solve(rounds: int) -> None:
    import numba as nb

    from parachute.core import kernel, kernel9
    from parachute.systems.presets import get_preset
    from parachute.systems.twobody import TwoBodyModel

    @nb.njit
    def dense(x, p, n, out):
        for _ in range(n):
            mm = np.zeros((9, 9))
            f = np.zeros(9)
            kernel9.system(x, p, 0.01, 3.7, 0.1, 0.6, mm, f)
            kernel9.solve(mm, f, out)
        return out[0]

    @nb.njit
    def structured(x, p, n, out):
        for _ in range(n):
            acc = kernel9.accelerations(x, p, 0.01, 3.7, 0.1, 0.6)
            for i in range(9):
                out[i] = acc[i]
        return out[0]

    @nb.njit
    def rigid(x, p, n, out):
        for _ in range(n):
            kernel.rhs(x, p, 0.01, 3.7, 0.1, 0.6, out)
        return out[0]

    pr = get_preset("mars-ringsail-9dof")
    m = TwoBodyModel(pr.params, None, pr.environment(pr.params))
    x = m.initial_state(pr.initial)
    p9 = m.pack()[0][1:]
    from parachute.model.dynamics import Model

    p6 = Model(get_preset("mars-ringsail").params).pack()[0][1:]
    n = 20_000
    a9, a6 = np.empty(9), np.empty(12)
    r_dense, t_s, t_d = _alternate(lambda: structured(x, p9, n, a9), lambda: dense(x, p9, n, a9), rounds)
    r_rigid, _, t_r = _alternate(lambda: structured(x, p9, n, a9), lambda: rigid(x[:12], p6, n, a6), rounds)
    _line("one 9-DoF acceleration, structured solve (kernel9.accelerations)", f"{t_s / n * 1e9:.0f} ns", 1.0)
    _line("  the dense 9x9 elimination it replaced", f"{t_d / n * 1e9:.0f} ns", 1.0 / r_dense)
    _line("  one 6-DoF right-hand side (kernel.rhs)", f"{t_r / n * 1e9:.0f} ns", 1.0 / r_rigid)


def two_body(n: int, rounds: int) -> None:
    from parachute.integrate import fast
    from parachute.systems import twobody
    from parachute.systems.presets import get_preset

    pr = get_preset("mars-ringsail-9dof")
    damper = 0.05 * twobody.critical_damping(pr.params)
    rigid, body2 = _rows("mars-ringsail", n), _rows("mars-ringsail-9dof", n, joint_damping=damper)
    r, t9, t6 = _alternate(_fly(None, body2), _fly(None, rigid), rounds)
    steps = []
    for y0s, ps, aps, eps in (rigid, body2):
        steps.append(len(fast.solve_one(y0s[0], ps[0], aps[0], eps[0], 400.0, 0.05)[2]))
    _line(f"{n} Mars runs, rigid (6-DoF), compiled", f"{n / t6:.0f} run/s", 1.0)
    _line(f"{n} Mars runs, two-body at a 5 % damper ({damper:.0f} N m s/rad)", f"{n / t9:.0f} run/s", r,
          "per run, target <= 5 x")  # fmt: skip
    _line("  its accepted steps against the rigid run's (first draw)", f"{steps[1]} / {steps[0]}", steps[1] / steps[0])


def stiff(n: int, rounds: int) -> None:
    from parachute.integrate import fast

    rigid, body2 = _rows("mars-ringsail", n), _rows("mars-ringsail-9dof", n, joint_damping=1e8)
    r, t9, t6 = _alternate(_fly(None, body2), _fly(None, rigid), rounds)
    steps = [len(fast.solve_one(y0s[0], ps[0], aps[0], eps[0], 400.0, 0.05)[2]) for y0s, ps, aps, eps in (rigid, body2)]
    _line(f"{n} Mars runs, two-body at joint_damping 1e8 (ROS34PW2)", f"{n / t9:.0f} run/s", r,
          "per run (RK45 would need > 2e6 steps)")  # fmt: skip
    _line("  its accepted steps against the rigid run's (first draw)", f"{steps[1]} / {steps[0]}", steps[1] / steps[0])
    print("  the crossover (one Mars two-body run each, ROS34PW2 time over RK45 time):")
    for d in (1e5, 3e5, 5e5, 1e6, 2e6):
        rows = _rows("mars-ringsail-9dof", 1, joint_damping=d)
        y0, p, ep = rows[0][0], rows[1][0], rows[3][0]
        g, q, c = np.zeros((3, 9)), np.zeros((9, 3)), np.zeros((3, 3))
        from parachute.core import kernel, kernel9

        kernel9.damper_coupling(y0, p[1:], kernel.density(ep, y0[kernel.I_H]), g, q, c)
        bound = 3.3 / (d * np.trace(c))
        ratio, _, _ = _alternate(_fly(None, rows, method="ROS34PW2"), _fly(None, rows, method="RK45"), rounds)
        auto = "ROS34PW2" if fast.stiff_step(y0, p, ep) else "RK45"
        _line(f"    joint_damping {d:.0e}: RK45 step bound {bound:.1e} s, auto takes {auto}", "", ratio)


def main() -> None:
    quick = "--quick" in sys.argv
    rounds = 3 if quick else 7
    print(f"{'figure':<62} {'value':>14} {'ratio':>10}")
    function_pointer(50 if quick else 200, rounds)
    structured_solve(rounds)
    two_body(20 if quick else 100, rounds)
    stiff(10 if quick else 50, rounds)


if __name__ == "__main__":
    main()
