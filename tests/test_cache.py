"""The one cache of the stored studies (parachute.io.cache): keys that every CPU agrees on, records
that a recompute reproduces, and no write outside the cache folder."""

import ast
import json
import math
import os
import subprocess
import sys

import numpy as np
import pytest

from parachute.io import cache
from parachute.repro import records as studies

STUDIES = sorted(studies.STUDIES)
#: The fields every record has, committed or computed (issue 31).
FIELDS = {"study", "key", "spec", "cost_s", "data"}


def _floats(obj, path=()):
    """Every float in a specification, with its path."""
    if isinstance(obj, bool):
        return
    if isinstance(obj, float):
        yield path, obj
    elif isinstance(obj, dict):
        for k, v in obj.items():
            yield from _floats(v, (*path, k))
    elif isinstance(obj, (list, tuple)):
        for i, v in enumerate(obj):
            yield from _floats(v, (*path, i))
    elif hasattr(obj, "__dataclass_fields__"):
        for k in obj.__dataclass_fields__:
            yield from _floats(getattr(obj, k), (*path, k))


def _replace(obj, path, value):
    import dataclasses

    if not path:
        return value
    head, rest = path[0], path[1:]
    if isinstance(obj, dict):
        return {**obj, head: _replace(obj[head], rest, value)}
    if isinstance(obj, (list, tuple)):
        out = list(obj)
        out[head] = _replace(obj[head], rest, value)
        return type(obj)(out)
    return dataclasses.replace(obj, **{head: _replace(getattr(obj, head), rest, value)})


def _nudged(spec, direction):
    for path, x in list(_floats(spec)):
        spec = _replace(spec, path, float(np.nextafter(x, direction)))
    return spec


# -- canonical form -----------------------------------------------------------------------------


def test_canonical_rounds_floats_to_twelve_digits():
    assert cache.canonical(0.009728031398235488) == cache.canonical(0.00972803139823549) == 0.00972803139824
    assert cache.canonical({"a": (1, 2.5, np.float64(1 / 3)), "b": [True, None, "x"]}) == \
        {"a": [1, 2.5, 0.333333333333], "b": [True, None, "x"]}  # fmt: skip
    assert cache.canonical([math.inf, -math.inf, math.nan]) == ["inf", "-inf", "nan"]
    assert cache.canonical(np.int64(7)) == 7 and isinstance(cache.canonical(np.int64(7)), int)


@pytest.mark.parametrize("bad", [np.zeros(2), object(), {1: "x"}, {1.5}])
def test_canonical_refuses_what_it_would_hash_by_repr(bad):
    with pytest.raises(TypeError, match="plain data|keys must be strings"):
        cache.canonical(bad)


@pytest.mark.parametrize("name", STUDIES)
def test_a_one_ulp_change_of_any_float_leaves_the_key(name):
    """Another CPU's exp or FMA moves a derived float by an ulp: the key must not see it."""
    spec = studies.get_study(name).spec()
    found = list(_floats(spec))
    ref = cache.canonical(spec)
    for direction in (math.inf, -math.inf):
        assert cache.canonical(_nudged(spec, direction)) == ref, f"{name}: all floats one ulp toward {direction}"
        for path, x in found:
            one = _replace(spec, path, float(np.nextafter(x, direction)))
            assert cache.canonical(one) == ref, f"{name}: {'/'.join(map(str, path))} = {x!r} one ulp toward {direction}"


def test_the_gap_sweep_spec_holds_derived_floats_and_they_are_rounded():
    """Table 4's z_CG range is K_1/m (a quotient): it is in the key only to 12 digits."""
    spec = studies.get_study("gap_sweep").spec()
    z = next(g for g in spec["gaps"] if g.name == "mars.z_cg")
    assert cache.canonical(z.lo) == float(f"{1.5745e5 / 3354:.12g}")


# -- the code closure ---------------------------------------------------------------------------


def _ast_imports(mod):
    tree = ast.parse(cache._module_file(mod).read_text(encoding="utf-8"))
    return cache._imported(mod, tree)


@pytest.mark.parametrize("name", STUDIES)
def test_the_closure_is_closed_and_leaves_out_the_cache(name):
    code = cache.closure(studies.get_study(name).entry)
    assert "io.cache" not in code and "repro.records" not in code
    for mod in code:
        missing = _ast_imports(mod) - set(code) - {"io.cache", "repro.records"}
        assert not missing, f"{name}: {mod} imports {missing}, outside the closure"


def test_the_gap_closure_holds_what_the_old_hand_list_missed():
    """gaps.cache_key's list left out ensemble, rigid, twobody and kernel9 (issue 31)."""
    assert {"studies.ensemble", "systems.rigid", "systems.twobody", "core.kernel9", "integrate.fast", "repro.gaps"} \
        <= set(cache.closure("parachute.repro.gaps"))


def test_function_level_and_string_imports_count():
    # simulate imports fast inside functions; params names twobody only as a string
    assert "integrate.fast" in _ast_imports("integrate.simulate.core")
    assert "systems.twobody" in _ast_imports("systems.registry")
    # a registry's lazy import by name (the package has none left; a user's module may)
    assert "systems.twobody" in cache._imported("model.params", ast.parse('X = "parachute.systems.twobody"'))


def test_a_docstring_does_not_enter_the_code_hash_but_code_does():
    src = 'def f(x):\n    """Doc."""\n    return x  # a comment\n'
    h = cache._code_only(ast.parse(src))
    assert h == cache._code_only(ast.parse(src.replace("Doc.", "Another doc.").replace("a comment", "other")))
    assert h != cache._code_only(ast.parse(src.replace("return x", "return -x")))


def test_an_unknown_entry_or_study_is_refused():
    with pytest.raises(ValueError, match="not a module of parachute"):
        cache.closure("nosuchmodule")
    with pytest.raises(ValueError, match="no study 'nope'; the studies are gap_sweep"):
        studies.get_study("nope")


# -- keys under numpy's other SIMD paths ----------------------------------------------------------


def _keys_script():
    return ("import json\nfrom parachute.repro import records as studies\n"
            "import numpy._core._multiarray_umath as m\n"
            "print(json.dumps({'keys': {n: s.key() for n, s in studies.STUDIES.items()},"
            " 'features': {k: bool(v) for k, v in m.__cpu_features__.items()},"
            " 'mars_rho': float(__import__('numpy').exp(-8000 / 11100.0) * 0.02)}))")  # fmt: skip


def test_keys_are_the_same_with_numpys_simd_dispatch_switched_off():
    """NPY_DISABLE_CPU_FEATURES turns off the highest group this CPU has (X86_V4 where there is
    AVX-512, else X86_V3): numpy then runs another machine's exp; the keys must not move."""
    import numpy._core._multiarray_umath as m

    found = [g for g in ("X86_V4", "X86_V3", "ASIMDHP", "ASIMD") if m.__cpu_features__.get(g)]
    if not found:
        pytest.skip("no dispatchable SIMD group on this CPU")
    group = found[0]
    env = {**os.environ, "NPY_DISABLE_CPU_FEATURES": group}
    out = subprocess.run([sys.executable, "-c", _keys_script()], env=env, capture_output=True, text=True, check=True)
    other = json.loads(out.stdout)
    assert other["features"][group] is False, f"{group} was not switched off: {other['features']}"
    assert other["keys"] == {n: s.key() for n, s in studies.STUDIES.items()}


# -- records ------------------------------------------------------------------------------------


@pytest.mark.parametrize("name", STUDIES)
def test_the_committed_record_is_current_and_whole(name):
    """The book reads each committed record: a stale one would be recomputed at every build
    (python -m parachute.repro.records refresh NAME rewrites it)."""
    study = studies.get_study(name)
    rec = cache.load(study, compute=False)
    assert rec.source == "stored", f"{name}: the committed record is stale; refresh it"
    doc = cache.read_record(rec.path, study.fmt)
    assert set(doc) == FIELDS
    assert doc["study"] == name and doc["spec"] == cache.canonical(study.spec())
    assert math.isfinite(rec.cost_s) and rec.cost_s > 0, f"{name}: the record's cost was not measured"


def test_load_writes_only_into_the_cache_folder(tmp_path, monkeypatch):
    monkeypatch.setenv("PARACHUTE_CACHE_DIR", str(tmp_path / "c"))
    calls = []
    study = cache.Study("toy", "parachute.model.aero", lambda: {"n": 3, "x": 0.1}, lambda s: calls.append(s) or {"y": s["n"] * 2},
                        stored=__import__("pathlib").Path("nowhere/toy.json"))  # fmt: skip
    tracked = [*cache._PKG.rglob("*.py"), *cache._PKG.rglob("*.json"), *(cache.ROOT / "notebooks" / "_data").glob("*")]
    before = {p: p.stat().st_mtime_ns for p in tracked}
    first = cache.load(study, root=tmp_path)
    assert first.source == "computed" and first.data == {"y": 6} and len(calls) == 1
    assert first.path.parent == tmp_path / "c" and not (tmp_path / "nowhere").exists()
    again = cache.load(study, root=tmp_path)
    assert again.source == "cache" and again.data == first.data and len(calls) == 1
    assert set(json.loads(first.path.read_text())) == FIELDS
    assert again.cost_s == first.cost_s >= 0
    assert {p: p.stat().st_mtime_ns for p in tracked} == before  # nothing in the package or the records
    with pytest.raises(cache.StaleStudyError, match="refresh toy"):
        cache.load(study, {"n": 4, "x": 0.1}, compute=False, root=tmp_path)


def test_the_cache_folder_follows_the_environment(monkeypatch, tmp_path):
    monkeypatch.setenv("PARACHUTE_CACHE_DIR", str(tmp_path))
    assert cache.cache_dir() == tmp_path.resolve()
    monkeypatch.delenv("PARACHUTE_CACHE_DIR")
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "x"))
    assert cache.cache_dir() == (tmp_path / "x" / "parachute").resolve()


# -- a recompute reproduces the committed record ------------------------------------------------


def _stored(name):
    return studies.load(name, compute=False)


def _reduced(name, tmp_path, monkeypatch):
    monkeypatch.setenv("PARACHUTE_CACHE_DIR", str(tmp_path))
    study = studies.get_study(name)
    rec = cache.load(study, study.reduced(study.spec()))
    assert rec.source == "computed" and rec.path.parent == tmp_path.resolve()
    assert set(cache.read_record(rec.path, study.fmt)) == FIELDS and math.isfinite(rec.cost_s)
    return rec


@pytest.mark.slow
def test_a_reduced_gap_sweep_reproduces_the_stored_points(tmp_path, monkeypatch):
    """The same points measured again: every column, at bounds from the measurements' own tolerances
    (the booleans exactly; the numbers within 1e-6 relative: the glide roots and the boundaries'
    1e-10 /deg xtol, the flown runs' rtol 1e-8 over a few hundred steps)."""
    from pandas.api.types import is_bool_dtype, is_numeric_dtype

    from parachute.repro import gaps

    fresh = gaps.frames(_reduced("gap_sweep", tmp_path, monkeypatch).data)
    stored = gaps.frames(_stored("gap_sweep").data)
    for case, df in fresh.items():
        old = stored[case].loc[df.index]
        assert list(df.columns) == list(old.columns), case
        for col in df.columns:
            a, b = df[col], old[col]
            if is_bool_dtype(a) or not is_numeric_dtype(a):
                assert list(a) == list(b), f"{case}.{col}"
            else:
                np.testing.assert_allclose(a.to_numpy(float), b.to_numpy(float), rtol=1e-6, atol=1e-9,
                                           err_msg=f"{case}.{col}")  # fmt: skip


@pytest.mark.slow
def test_a_reduced_joint_map_reproduces_the_stored_points(tmp_path, monkeypatch):
    """Four grid points flown again; the modes at the eigensolver's few-eps level and the descents
    within the compiled RK45's global error over a Mars descent (1e-6 relative)."""
    import pandas as pd

    fresh = _reduced("twobody_map", tmp_path, monkeypatch).data
    stored = _stored("twobody_map").data
    assert set(fresh) == set(stored) and set(fresh["attrs"]) == set(stored["attrs"])
    for k, v in fresh["attrs"].items():
        assert v == pytest.approx(stored["attrs"][k], rel=1e-9), k
    a, b = pd.DataFrame(fresh["rows"]), pd.DataFrame(stored["rows"])
    assert list(a.columns) == list(b.columns)
    b = b.set_index(["stiffness_ratio", "damping_fraction"])
    for _, row in a.iterrows():
        ref = b.loc[(row.stiffness_ratio, row.damping_fraction)]
        for col in a.columns.drop(["stiffness_ratio", "damping_fraction"]):
            if col == "flown":
                assert bool(row[col]) == bool(ref[col])
            else:
                assert row[col] == pytest.approx(ref[col], rel=1e-6, abs=1e-12, nan_ok=True), col


@pytest.mark.slow
def test_a_reduced_sensitivity_study_reproduces_the_stored_half(tmp_path, monkeypatch):
    """min C_Nα at N/2: Saltelli's sample of N/2 is the first rows of the sample of N, so the fresh
    'full' indices are the stored 'half' ones.  The outputs are boundaries found to 1e-10 /deg
    (xtol); over their spread (σ ≈ 2e-3 /deg) that moves an index by < 1e-6."""
    fresh = _reduced("sensitivity_study", tmp_path, monkeypatch).data["outputs"]["cn_alpha_min"]
    stored = _stored("sensitivity_study").data["outputs"]["cn_alpha_min"]
    assert set(fresh) == set(stored) and fresh["names"] == stored["names"]
    assert fresh["n"] == stored["n_half"]
    for k in ("S1", "S1_conf", "ST", "ST_conf"):
        np.testing.assert_allclose(fresh["full"][k], stored["half"][k], atol=1e-6, err_msg=k)


@pytest.mark.slow
def test_a_reduced_identify_study_reproduces_the_stored_fits(tmp_path, monkeypatch):
    """Two twins and a short chain instead of 40 and 10,000: the fits that do not depend on those
    (the Earth drop, the short case, the Mars fit) are the stored ones to within 1 % of their
    standard deviation.  least_squares stops at ftol = 1e-9 of the cost C, which leaves a parameter
    within sd * sqrt(2 ftol C) of its optimum, 3e-3 sd for C near 5e3; the coverage and the chain
    are compared by shape (their size is what was reduced).  The coning output-error fit is left out:
    it stalls in a narrow valley (chapter 13) and where it stops moves with the last bits."""
    from parachute.studies.identify import study_result

    fresh = study_result(_reduced("identify_study", tmp_path, monkeypatch).data)
    stored = study_result(_stored("identify_study").data)
    assert set(fresh) == set(stored)
    for part in ("earth", "short", "mars"):
        assert set(fresh[part]) == set(stored[part]), part
    for part, sd in (("earth", stored["earth"]["sd"]), ("mars", stored["mars"]["sd"])):
        np.testing.assert_allclose(fresh[part]["values"], stored[part]["values"], rtol=0, atol=0.01 * np.max(sd),
                                   err_msg=part)  # fmt: skip
    sd_short = np.sqrt(np.diag(stored["short"]["cov"]))
    np.testing.assert_array_less(np.abs(fresh["short"]["values"] - stored["short"]["values"]), 0.01 * sd_short)
    assert fresh["coverage"]["z"].shape[1:] == stored["coverage"]["z"].shape[1:]
    assert fresh["coverage_headline"]["z"].shape == (2, 3) and stored["coverage_headline"]["z"].shape[1:] == (3,)
    assert fresh["posterior"]["samples"].shape[1:] == stored["posterior"]["samples"].shape[1:]
