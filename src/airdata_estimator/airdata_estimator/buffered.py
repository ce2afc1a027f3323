"""Calling a CasADi function on NumPy arrays in place, without the per-call conversions.

``f(x0=DM, p=DM, ...)`` converts every argument to a DM and every result back, and builds a
dict each time: at L = 20 that was 0.2-0.25 ms of a 0.5-0.8 ms MHE solve, and ~0.1 ms of the
arrival-cost update's sigma-point map. CasADi's ``Function.buffer()`` (a FunctionBuffer)
evaluates on memory the caller owns instead: :class:`BufferedCall` keeps one NumPy array per
input and per requested output, points the buffer at them once, and per call only copies the
new values in and the results out. The numbers are the ordinary call's (tested).

Arrays are column-major (CasADi's storage order), so an (n, m) input takes an (n, m) array
as the ordinary call does, or a length-n vector for every column. Only dense inputs and
outputs are supported. The arrays belong to the object: one call at a time (not
thread-safe; the estimators step on one thread).
"""
from __future__ import annotations

import casadi as ca
import numpy as np


class BufferedCall:
    """``call = BufferedCall(f, outputs=("x", "f"))``; ``call(x0=w0, p=par)`` -> the outputs
    (copies, in the order given), or positional: ``call(a, b, c)``. Inputs not given keep
    their last value (initially zero); ``call.inputs[name]`` sets one for good (e.g. bounds).
    Outputs not requested are not computed."""

    def __init__(self, f: ca.Function, outputs: tuple[str, ...] | None = None):
        self.f = f
        self.names_in = list(f.name_in())
        self.names_out = list(f.name_out()) if outputs is None else list(outputs)
        self.inputs = {name: self._array(f.sparsity_in(i), f"input {name}") for i, name in enumerate(self.names_in)}
        self.outputs = {name: self._array(f.sparsity_out(name), f"output {name}") for name in self.names_out}
        self._buffer, self._evaluate = f.buffer()
        for i, name in enumerate(self.names_in):
            self._buffer.set_arg(i, memoryview(self.inputs[name].reshape(-1, order="F")))
        for name in self.names_out:
            self._buffer.set_res(f.index_out(name), memoryview(self.outputs[name].reshape(-1, order="F")))

    def _array(self, sp: ca.Sparsity, what: str) -> np.ndarray:
        if not sp.is_dense():
            raise ValueError(f"BufferedCall: {self.f.name()}'s {what} is sparse; only dense ones are supported")
        return np.zeros((sp.size1(), sp.size2()), order="F")

    def __call__(self, *args, **named) -> tuple[np.ndarray, ...]:
        for name, value in [*zip(self.names_in, args), *named.items()]:
            # a vector is a column, repeated over the columns of a matrix input (the ordinary
            # call broadcasts it so, as for the arguments a mapped function shares)
            self.inputs[name][...] = np.reshape(value, (-1, 1)) if np.ndim(value) == 1 else value
        self._evaluate()
        return tuple(self.outputs[name].copy() for name in self.names_out)

    def stats(self) -> dict:
        """The function's statistics for the last call (a solver's return_status, iter_count)."""
        return self._buffer.stats()
