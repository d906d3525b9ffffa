"""Compiled evaluation (compiled.py): the same values to the bit, compiled once per function
and reused from disk, and the virtual machine when compiling is off or fails. The suite runs
with compiling off (conftest.py); these tests switch it on with their own cache folder."""

import shutil

import casadi as ca
import numpy as np
import pytest

from optigait import compiled as comp
from optigait.transcription import SCHEMES
from optigait.transcription.tests.test_derivatives import _ocp

pytestmark = pytest.mark.skipif(shutil.which("gcc") is None, reason="needs a C compiler")


@pytest.fixture
def compiling(tmp_path, monkeypatch):
    monkeypatch.setenv(comp.COMPILE_ENV, "1")
    monkeypatch.setenv("OPTIGAIT_CACHE", str(tmp_path))
    return tmp_path / comp.FOLDER


def _values(functions, tr, rng):
    w, lam_g = rng.normal(0.0, 1.0, tr.n_variables), rng.normal(0.0, 1.0, tr.lbg.size)
    return [
        np.asarray(ca.densify(functions["grad_f"](w, tr.parameters)[1])),
        np.asarray(ca.densify(functions["jac_g"](w, tr.parameters)[1])),
        np.asarray(ca.densify(functions["hess_lag"](w, tr.parameters, 0.7, lam_g))),
    ]


@pytest.mark.parametrize("scheme", sorted(SCHEMES))
def test_compiled_derivatives_equal_the_virtual_machines_to_the_bit(compiling, scheme):
    tr = SCHEMES[scheme](_ocp(), 7)
    plain, built = tr.derivatives(), tr.derivatives(evaluate=comp.compiled)
    assert sorted(p.suffix for p in compiling.glob("*.so")) == [".so"] * 3  # gradient, Jacobian, Hessian of one interval
    for _ in range(3):
        rng = np.random.default_rng(_)
        for a, b in zip(_values(plain, tr, rng), _values(built, tr, np.random.default_rng(_))):
            assert np.max(np.abs(a)) > 0 and np.array_equal(a, b)


def test_a_library_is_compiled_once_and_loaded_after(compiling):
    tr = SCHEMES["euler"](_ocp(), 5)
    tr.derivatives(evaluate=comp.compiled)
    first = {p.name: p.stat().st_mtime_ns for p in compiling.glob("*.so")}
    again = SCHEMES["euler"](_ocp(), 5).derivatives(evaluate=comp.compiled)  # another build of the same NLP
    assert {p.name: p.stat().st_mtime_ns for p in compiling.glob("*.so")} == first
    other = SCHEMES["euler"](_ocp(), 6)  # another mesh: other constants, other libraries
    other.derivatives(evaluate=comp.compiled)
    assert len(list(compiling.glob("*.so"))) == 6
    assert again["hess_lag"].n_out() == 1


def test_off_or_failing_compiler_keeps_the_function(compiling, monkeypatch):
    f = ca.Function("sq", [x := ca.SX.sym("x")], [x * x])
    monkeypatch.setenv(comp.COMPILE_ENV, "0")
    assert comp.compiled([f]) == [f] and not compiling.exists()
    monkeypatch.setenv(comp.COMPILE_ENV, "1")
    monkeypatch.setenv(comp.COMPILER_ENV, shutil.which("false"))  # a compiler that always fails
    with pytest.warns(UserWarning, match="virtual machine"):
        assert comp.compiled([f])[0] is f
    assert not list(compiling.glob("*.so")) and not [p for p in compiling.iterdir() if p.is_dir()]
    monkeypatch.delenv(comp.COMPILER_ENV)
    g, h = comp.compiled([f, f])  # the same function twice: one library
    assert g is not f and float(g(3.0)) == 9.0 == float(h(3.0)) and len(list(compiling.glob("sq_*.so"))) == 1
