"""Compiled CasADi functions (codegen.py): the same numbers, cached, and a clean fallback."""
import logging

import casadi as ca
import numpy as np
import pytest

from airdata_estimator import codegen
from airdata_estimator import mhe as mhe_module
from airdata_estimator.mhe import MHE
from airdata_estimator.samples import Sample
from airdata_estimator.settings import load_settings


@pytest.fixture
def cache(tmp_path, monkeypatch):
    monkeypatch.setenv("AIRDATA_CACHE_DIR", str(tmp_path))
    mhe_module._built.cache_clear()  # MHEs built by other tests in this process (mhe._built)
    yield tmp_path
    mhe_module._built.cache_clear()


def _function():
    x, y = ca.SX.sym("x", 3), ca.SX.sym("y")
    return ca.Function("probe", [x, y], [ca.sin(x) * y + x ** 2, ca.sum1(ca.exp(x)) * y])


def test_a_compiled_function_gives_the_interpreted_numbers_and_is_cached(cache, caplog):
    f = _function()
    x, y = np.array([0.3, -1.2, 2.5]), 0.7
    with caplog.at_level(logging.INFO, logger="airdata_estimator.codegen"):
        g, path = codegen.compiled_function(f)
        assert g is not None, path
        assert sum("compiling" in r.getMessage() for r in caplog.records) == 1
        g2, path2 = codegen.compiled_function(_function())  # the same function rebuilt: from the cache
        assert path2 == path and sum("compiling" in r.getMessage() for r in caplog.records) == 1
    for a, b in zip(f(x, y), g2(x, y)):
        np.testing.assert_allclose(np.asarray(b), np.asarray(a), rtol=1e-14, atol=1e-14)
    assert path.startswith(str(cache))


def test_a_different_function_gets_its_own_library(cache):
    x = ca.SX.sym("x", 3)
    _, p1 = codegen.compiled_function(_function())
    _, p2 = codegen.compiled_function(ca.Function("probe", [x, ca.SX.sym("y")], [2 * x, ca.sum1(x)]))
    assert p1 != p2


def test_without_a_compiler_it_says_why_and_the_mhe_runs_interpreted(cache, monkeypatch, caplog):
    monkeypatch.setenv("CC", "/nonexistent/cc")
    g, why = codegen.compiled_function(_function())
    assert g is None and "no C compiler" in why and "/nonexistent/cc" in why
    with caplog.at_level(logging.WARNING, logger="airdata_estimator.codegen"):
        mhe = MHE(load_settings("default", window=4))
    assert mhe.nlp.compiled == ""
    assert any("interpreted" in r.getMessage() for r in caplog.records)
    assert not list(cache.rglob("*.so"))


def test_a_failing_compiler_says_so_and_leaves_no_library(cache, monkeypatch):
    monkeypatch.setenv("CC", "false")  # found, exits 1
    g, why = codegen.compiled_function(_function())
    assert g is None and "compiling" in why and "failed" in why
    assert not list(cache.rglob("*.so")) and not list(cache.rglob(".*.so.*"))


def _samples(n=30):
    """Straight level flight at 18 m/s in a 3 m/s north wind, a little vertical motion."""
    out = []
    for k in range(n):
        t = 0.1 * k
        out.append(Sample(t=t, fz=-9.6 - 0.2 * np.sin(t), q=0.01 * np.cos(t), v_ned=(21.0, 0.0, 0.3 * np.sin(0.5 * t)),
                          euler=(0.0, 0.03, 0.0), pitot=18.0, h=100.0 - 0.6 * np.cos(0.5 * t)))
    return out


@pytest.mark.parametrize("solver", ["rti", "fast"])
def test_the_compiled_mhe_gives_the_interpreted_estimates(cache, solver):
    settings = load_settings("default", window=6, solver=solver)
    compiled, interpreted = MHE(settings), MHE(settings.replace(codegen=False))
    assert compiled.nlp.compiled.startswith(str(cache)) and interpreted.nlp.compiled == ""
    for s in _samples():
        a, b = compiled.step(s), interpreted.step(s)
        assert a.solver.iterations == b.solver.iterations
        for key in ("airspeed", "alpha_aero", "beta"):
            assert getattr(a, key) == pytest.approx(getattr(b, key), rel=1e-9, abs=1e-9), key
        np.testing.assert_allclose(np.concatenate([a.x, a.p]), np.concatenate([b.x, b.p]), rtol=1e-9, atol=1e-9)


def test_a_reset_reuses_the_built_functions(cache):
    """A fresh MHE with the same settings (a reset to the prior) does not build again."""
    settings = load_settings("default", window=5)
    a, b = MHE(settings), MHE(settings)
    assert a.nlp is b.nlp and a._ukf_map is b._ukf_map
    assert MHE(settings.replace(window=6)).nlp is not a.nlp
    for s in _samples(12):  # and they do not share state: the same data give the same estimates
        ea = a.step(s)
    for s in _samples(12):
        eb = b.step(s)
    np.testing.assert_array_equal(np.concatenate([ea.x, ea.p]), np.concatenate([eb.x, eb.p]))


@pytest.mark.parametrize("solver", ["ipopt", "fast", "rti"])
def test_the_buffered_solver_call_gives_the_plain_call(cache, solver):
    """_WindowNLP.solve goes through buffered.BufferedCall: the same solution, cost, status and
    iteration count as the ordinary call with DM arguments."""
    mhe = MHE(load_settings("default", window=5, solver=solver))
    calls = []
    solve = mhe.nlp.solve

    def recording(w0, par):
        calls.append((w0.copy(), par.copy()))
        return solve(w0, par)

    mhe.nlp.solve = recording
    for s in _samples(12):
        mhe.step(s)
    assert len(calls) == 7
    nlp = mhe.nlp
    for w0, par in calls[-3:]:
        w, ok, status, iterations, cost = solve(w0, par)
        sol = nlp.solver(x0=w0, p=par, lbx=nlp.lbw, ubx=nlp.ubw, lbg=0.0, ubg=0.0)
        stats = nlp.solver.stats()
        np.testing.assert_array_equal(w, np.asarray(sol["x"]).ravel())
        assert cost == float(sol["f"]) and status == stats["return_status"] and iterations == stats["iter_count"]
        assert ok
