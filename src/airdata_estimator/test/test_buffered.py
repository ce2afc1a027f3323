"""buffered.BufferedCall: the ordinary call's numbers without its conversions."""
import casadi as ca
import numpy as np
import pytest

from airdata_estimator.buffered import BufferedCall


def _function():
    a, b, c = ca.SX.sym("a", 3, 4), ca.SX.sym("b", 3), ca.SX.sym("c")
    return ca.Function("probe", [a, b, c], [ca.mtimes(a.T, b) * c, ca.sin(a) + c, ca.sum1(b)],
                       ["a", "b", "c"], ["y", "z", "s"])


def test_matrix_vector_and_scalar_inputs_give_the_ordinary_results():
    f, call = _function(), BufferedCall(_function())
    rng = np.random.default_rng(3)
    for _ in range(3):  # repeated calls on new values
        a, b, c = rng.normal(size=(3, 4)), rng.normal(size=3), float(rng.normal())
        expected = [np.asarray(v) for v in f(a, b, c)]
        for got in (call(a, b, c), call(a=a, b=b, c=c)):
            for g, e in zip(got, expected):
                assert g.shape == e.shape
                np.testing.assert_array_equal(g, e)


def test_inputs_not_given_keep_their_value_and_results_are_copies():
    call = BufferedCall(_function(), outputs=("s", "y"))
    call.inputs["a"][:] = 1.0
    s, y = call(b=[1.0, 2.0, 3.0], c=2.0)
    assert s[0, 0] == 6.0 and np.all(y == 12.0)
    s2, _ = call(b=[0.0, 0.0, 1.0])  # c stays 2, a stays ones
    assert s2[0, 0] == 1.0 and s[0, 0] == 6.0  # the first result was not overwritten


def test_a_sparse_input_is_refused_by_name():
    x = ca.SX.sym("x", ca.Sparsity.diag(3))
    with pytest.raises(ValueError, match="probe's input x is sparse"):
        BufferedCall(ca.Function("probe", [x], [ca.sum1(ca.sum2(x))], ["x"], ["y"]))


def test_a_vector_fills_every_column_as_the_ordinary_call_broadcasts_it():
    a, b = ca.SX.sym("a", 2), ca.SX.sym("b")
    f = ca.Function("probe", [a, b], [a * b]).map(4)  # inputs (2, 4) and (1, 4)
    ordinary = np.asarray(f(np.array([1.0, -2.0]), np.arange(4.0)))
    (got,) = BufferedCall(f)(np.array([1.0, -2.0]), np.arange(4.0)[None, :])
    np.testing.assert_array_equal(got, ordinary)
