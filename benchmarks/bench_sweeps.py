"""Benchmarks (not tests): batched stability sweeps against the one-at-a-time path, one process.

Run with ``.venv/bin/python benchmarks/bench_sweeps.py``.  Each figure is printed
with its ratio to the one-at-a-time path measured in the same run (the 100x100 grid's
one-at-a-time time is measured on a random subset of its cells and scaled), and the
largest difference between the two results.  Targets (issue 11): 100-point boundary
under 0.1 s, 100x100 grid under 10 s, agreement to 1e-6; per-draw stability of 1000
Monte Carlo draws under 50 ms.  Nothing here asserts.
"""

from __future__ import annotations

import time

import numpy as np


def _best(fn, reps: int = 3):
    best, out = np.inf, None
    for _ in range(reps):
        t0 = time.perf_counter()
        out = fn()
        best = min(best, time.perf_counter() - t0)
    return best, out


def main(n_sub: int = 100) -> None:
    from parachute.studies import ensemble
    from parachute.analysis import stability, sweep
    from parachute.systems.presets import BASELINE, get_preset

    sweep.analyze_many([BASELINE])  # warm numpy's code paths

    # Fig. 6: 100 densities
    rho = np.linspace(0.05, 1.5, 100)
    t_new, df = _best(lambda: stability.boundary(BASELINE, "density", rho))
    t0 = time.perf_counter()
    ref = np.array([stability.min_cn_alpha(BASELINE.replace(density=float(r))) for r in rho])
    t_old = time.perf_counter() - t0
    d_b = np.max(np.abs(df["cn_alpha_min"].to_numpy() - ref))

    # 100 x 100 grid over (rho, k)
    k = np.linspace(0.0, 1.5, 100)
    rr, kk = np.meshgrid(rho, k)
    batch = sweep.ParameterBatch.from_base(BASELINE, density=rr.ravel(), ai_scale=kk.ravel())
    t_grid, grid = _best(lambda: sweep.min_cn_alpha_many(batch), reps=1)
    cells = np.random.default_rng(1).choice(batch.n, n_sub, replace=False)
    t0 = time.perf_counter()
    ref_g = np.array([stability.min_cn_alpha(batch.params(int(i))) for i in cells])
    t_grid_old = (time.perf_counter() - t0) * batch.n / n_sub
    d_g = np.max(np.abs(grid[cells] - ref_g))

    # per-draw stability of 1000 Monte Carlo draws (Mars preset, default spread)
    pr = get_preset("mars-ringsail")
    draws = ensemble.draw(pr, 1000, seed=1)
    params = [pr.params.replace(**{c: float(v) for c, v in row.items() if c in sweep.FIELDS})
              for _, row in draws.iterrows()]  # fmt: skip
    scale = draws["density_scale"].to_numpy()
    p_scaled = [p.replace(density=p.density * s) for p, s in zip(params, scale)]

    def batched():
        b = sweep.ParameterBatch.from_params(params)
        return sweep.analyze_many(b.replace(density=b.density * scale))

    t_mc, res = _best(batched)
    t0 = time.perf_counter()
    old = [ensemble.packing.start_stability(p, 1.0) for p in p_scaled]
    t_mc_old = time.perf_counter() - t0
    agree = sum(
        (bool(res.long_stable[i]) == o[0]) and (res.lat_verdict[i] == o[1]) for i, o in enumerate(old)
    )

    print(f"100-point boundary (Fig. 6)      batched {t_new * 1e3:8.1f} ms   one-at-a-time {t_old:7.2f} s"
          f"   ratio {t_old / t_new:6.0f} x   max diff {d_b:.1e} /deg")  # fmt: skip
    print(f"100x100 grid (rho, k)            batched {t_grid:8.2f} s    one-at-a-time {t_grid_old:7.1f} s"
          f"   ratio {t_grid_old / t_grid:6.0f} x   max diff {d_g:.1e} /deg"
          f"   (one-at-a-time: {n_sub} cells, scaled)")  # fmt: skip
    print(f"1000 draws, per-draw stability   batched {t_mc * 1e3:8.1f} ms   one-at-a-time {t_mc_old:7.2f} s"
          f"   ratio {t_mc_old / t_mc:6.0f} x   verdicts agree {agree}/1000")  # fmt: skip


if __name__ == "__main__":
    main()
