"""The compiled integrator before and after its split (issue 32): A/B in one run, new / old.

Run with ``.venv/bin/python benchmarks/bench_split.py [--old REF] [--rounds 3] [--compile] [--aa]``.
Nothing here asserts.  The old code is the package of commit ``REF`` (default ``73bfffe``, the
last one with ``parachute/integrate/fast.py`` in one file), extracted with ``git archive``
under ``_build/bench_split/REF`` (numba caches it there, so a second run does not compile it
again).  Two worker processes, one per tree, fly the same rows on one thread each; the
driver times them interleaved (old, new, then new, old in the next round) and reports the
best of the rounds of each and the ratio new / old.  The times are the workers' CPU times
(``time.process_time``, all threads): on a shared machine the wall time also counts the
other jobs' turns.  Each worker first prints a hash of
every workload's output: the two must agree (the split is bit for bit).  ``--compile`` also
times a cold compile of each tree (``fast.warm()`` and a stiff two-body run, in a fresh
``NUMBA_CACHE_DIR``); ``--aa`` flies the old tree against itself (the noise of the ratios).
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

WORKER = r'''
import hashlib, json, sys, time
import numpy as np
from parachute.studies import ensemble
from parachute.core import kernel9
from parachute.integrate import fast

def rows(name, n, **fixed):
    d = ensemble.draw(name, n, seed=3)
    for k, v in fixed.items():
        d[k] = v
    return tuple(np.ascontiguousarray(a, float) for a in ensemble.pack_runs(d, name, stability=False)[:4])

m6 = rows("mars-ringsail", 64)
from parachute.systems import twobody
from parachute.systems.presets import get_preset
damper = 0.05 * twobody.critical_damping(get_preset("mars-ringsail-9dof").params)
b9 = rows("mars-ringsail-9dof", 16, joint_damping=damper)
s9 = rows("mars-ringsail-9dof", 8, joint_damping=1e8)
WORK = {
    "solve_many, 64 Mars runs (6-DoF, RK45)": lambda: fast.solve_many(*m6, 400.0, 0.05),
    "solve_many, 16 two-body runs, 5 % damper (RK45)": lambda: fast.solve_many(*b9, 400.0, 0.05),
    "solve_many, 8 two-body runs, damper 1e8 (ROS34PW2)": lambda: fast.solve_many(*s9, 400.0, 0.05),
    "solve_one x 16, Mars (6-DoF, 400 s at 0.05 s)":
        lambda: [fast.solve_one(m6[0][i], m6[1][i], m6[2][i], m6[3][i], 400.0, 0.05)[1] for i in range(16)],
    "sample_many, 32 Mars runs, 200 s at 0.1 s, specific force":
        lambda: (lambda s: (s.states, s.specific_force))(fast.sample_many(*(a[:32] for a in m6), 2001, 0.1, 1e-8, 1e-8, True)),
}

def digest(out):
    h = hashlib.sha256()
    for a in (out if isinstance(out, (list, tuple)) else [out]):
        h.update(np.ascontiguousarray(a).tobytes())
    return h.hexdigest()[:16]

print(json.dumps({name: digest(f()) for name, f in WORK.items()}), flush=True)
for line in sys.stdin:
    f = WORK[line.strip()]
    t0 = time.process_time()
    f()
    print(time.process_time() - t0, flush=True)
'''

COLD = r'''
import time
t0 = time.perf_counter()
import numpy as np
from parachute.integrate import fast
fast.warm()
from parachute.studies import ensemble
d = ensemble.draw("mars-ringsail-9dof", 1, seed=3); d["joint_damping"] = 1e8
y0s, ps, aps, eps, _ = ensemble.pack_runs(d, "mars-ringsail-9dof", stability=False)
fast.solve_one(y0s[0], ps[0], aps[0], eps[0], 1.0, 0.5)
print(time.perf_counter() - t0)
'''


def _old_tree(ref: str) -> Path:
    dest = ROOT / "_build" / "bench_split" / ref
    if not (dest / "parachute" / "__init__.py").is_file():
        dest.mkdir(parents=True, exist_ok=True)
        archive = subprocess.run(["git", "-C", str(ROOT), "archive", ref, "parachute"], check=True, capture_output=True)
        subprocess.run(["tar", "-x", "-C", str(dest)], input=archive.stdout, check=True)
    return dest


def _env(tree: Path, **extra) -> dict:
    env = dict(os.environ, PYTHONPATH=str(tree), PARACHUTE_THREADS="1", **extra)
    env.setdefault("PARACHUTE_CACHE_DIR", str(ROOT / "_build" / "cache"))
    return env


def _start(tree: Path) -> tuple[subprocess.Popen, dict]:
    proc = subprocess.Popen([sys.executable, "-c", WORKER], env=_env(tree), cwd=tree, text=True,
                            stdin=subprocess.PIPE, stdout=subprocess.PIPE)  # fmt: skip
    return proc, json.loads(proc.stdout.readline())


def _time(proc: subprocess.Popen, name: str) -> float:
    proc.stdin.write(name + "\n")
    proc.stdin.flush()
    return float(proc.stdout.readline())


def cold_compile(trees: dict) -> None:
    for label, tree in trees.items():
        with tempfile.TemporaryDirectory() as cache:
            out = subprocess.run([sys.executable, "-c", COLD], env=_env(tree, NUMBA_CACHE_DIR=cache), cwd=tree,
                                 check=True, capture_output=True, text=True)  # fmt: skip
        trees[label] = float(out.stdout.split()[-1])
    print(f"{'cold compile (warm() and a stiff two-body run)':<62} old {trees['old']:7.1f} s  "
          f"new {trees['new']:7.1f} s  {trees['new'] / trees['old']:6.2f} x")


def main() -> None:
    args = sys.argv[1:]
    ref = args[args.index("--old") + 1] if "--old" in args else "73bfffe"
    rounds = int(args[args.index("--rounds") + 1]) if "--rounds" in args else 3
    trees = {"old": _old_tree(ref), "new": ROOT}
    if "--aa" in args:  # the noise floor: the old tree against itself
        trees["new"] = trees["old"]
    if "--compile" in args:
        cold_compile(dict(trees))
    procs = {}
    for label, tree in trees.items():
        procs[label] = _start(tree)
    hashes = {label: h for label, (_, h) in procs.items()}
    same = {name: hashes["old"][name] == hashes["new"][name] for name in hashes["new"]}
    best = {name: {"old": float("inf"), "new": float("inf")} for name in hashes["new"]}
    for r in range(rounds):
        order = ("old", "new") if r % 2 == 0 else ("new", "old")
        for name in best:
            for label in order:
                best[name][label] = min(best[name][label], _time(procs[label][0], name))
    for proc, _ in procs.values():
        proc.stdin.close()
        proc.wait()
    print(f"old = {ref}, new = the working tree; CPU time, best of {rounds} interleaved rounds, one thread")
    print(f"{'workload':<62} {'old [s]':>9} {'new [s]':>9} {'new/old':>8}  bit-identical")
    for name, b in best.items():
        print(f"{name:<62} {b['old']:9.3f} {b['new']:9.3f} {b['new'] / b['old']:8.3f}  {same[name]}")


if __name__ == "__main__":
    main()
