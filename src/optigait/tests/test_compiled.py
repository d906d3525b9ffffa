"""Compiled evaluation (compiled.py): the same values to the bit, compiled once per function
and reused from disk, compiled once when two ask at once, and the virtual machine whenever
compiling is off or anything on the way fails. The suite runs with compiling off
(conftest.py); these tests switch it on with their own cache folder."""

import shutil
import threading

import casadi as ca
import numpy as np
import pytest

from optigait import compiled as comp
from optigait.cache import CACHE_ENV
from optigait.transcription import SCHEMES
from optigait.transcription.tests.test_derivatives import _ocp

pytestmark = pytest.mark.skipif(shutil.which(comp.DEFAULT_COMPILER) is None, reason="needs a C compiler")


@pytest.fixture
def compiling(tmp_path, monkeypatch):
    monkeypatch.setenv(comp.COMPILE_ENV, "1")
    monkeypatch.delenv(comp.COMPILER_ENV, raising=False)
    monkeypatch.setenv(CACHE_ENV, str(tmp_path))
    return tmp_path / comp.FOLDER


def _script(path, body: str) -> str:
    path.write_text("#!/bin/sh\n" + body + "\n")
    path.chmod(0o755)
    return str(path)


def _square() -> ca.Function:
    x = ca.SX.sym("x")
    return ca.Function("sq", [x], [x * x])


def _values(functions, tr, seed):
    rng = np.random.default_rng(seed)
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
    assert len(list(compiling.glob("*.so"))) == 3  # gradient, Jacobian, Hessian of one interval
    for seed in range(3):
        for a, b in zip(_values(plain, tr, seed), _values(built, tr, seed)):
            assert np.max(np.abs(a)) > 0 and np.array_equal(a, b)


def test_a_library_is_compiled_once_and_loaded_after(compiling):
    SCHEMES["euler"](_ocp(), 5).derivatives(evaluate=comp.compiled)
    first = {p.name: p.stat().st_mtime_ns for p in compiling.glob("*.so")}
    again = SCHEMES["euler"](_ocp(), 5).derivatives(evaluate=comp.compiled)  # another build of the same NLP
    assert {p.name: p.stat().st_mtime_ns for p in compiling.glob("*.so")} == first
    SCHEMES["euler"](_ocp(), 6).derivatives(evaluate=comp.compiled)  # another mesh: other constants, other libraries
    assert len(list(compiling.glob("*.so"))) == 6 and not list(compiling.glob("*.build"))
    assert again["hess_lag"].n_out() == 1


def test_two_asking_at_once_compile_once(compiling, tmp_path, monkeypatch):
    runs = tmp_path / "runs"
    # a compiler that counts its compiles and takes its time, so that the second asks while the first compiles
    gcc = shutil.which(comp.DEFAULT_COMPILER)
    monkeypatch.setenv(comp.COMPILER_ENV, _script(tmp_path / "cc", f'case "$*" in *-o*) echo run >> {runs}; sleep 1;; esac\nexec {gcc} "$@"'))
    results = []
    threads = [threading.Thread(target=lambda: results.append(comp.compiled([_square()]))) for _ in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert runs.read_text().count("run") == 1
    assert [float(r[0](3.0)) for r in results] == [9.0, 9.0] and all(not r[0].is_a("SXFunction") for r in results)


def test_off_or_failing_compiler_keeps_the_function(compiling, tmp_path, monkeypatch):
    f = _square()
    for off in ("0", "off"):
        monkeypatch.setenv(comp.COMPILE_ENV, off)
        assert comp.compiled([f]) == [f] and not compiling.exists()
    monkeypatch.setenv(comp.COMPILE_ENV, "1")
    monkeypatch.setenv(comp.COMPILER_ENV, _script(tmp_path / "broken", "echo 'cc: internal error' >&2; exit 1"))
    with pytest.warns(UserWarning, match="internal error.*virtual machine"):
        assert comp.compiled([f])[0] is f
    assert not list(compiling.glob("*.so")) and not list(compiling.glob("*.build"))
    monkeypatch.setenv(comp.COMPILER_ENV, str(tmp_path / "nowhere"))
    with pytest.warns(UserWarning, match="not found"):
        assert comp.compiled([f])[0] is f
    monkeypatch.delenv(comp.COMPILER_ENV)
    g, h = comp.compiled([f, f])  # the same function twice: one library
    assert g is not f and float(g(3.0)) == 9.0 == float(h(3.0)) and len(list(compiling.glob("sq_*.so"))) == 1


def test_unusable_cache_or_library_falls_back_or_recompiles(compiling, tmp_path, monkeypatch):
    f = _square()
    blocked = tmp_path / "a-file"
    blocked.write_text("")
    monkeypatch.setenv(CACHE_ENV, str(blocked))  # the cache folder cannot be made
    with pytest.warns(UserWarning, match="cannot compile"):
        assert comp.compiled([f])[0] is f
    monkeypatch.setenv(CACHE_ENV, str(tmp_path))
    comp.compiled([f])
    library = next(compiling.glob("sq_*.so"))
    library.write_bytes(b"")  # cut short on disk
    with pytest.warns(UserWarning, match="does not load"):
        g = comp.compiled([f])[0]
    assert not g.is_a("SXFunction") and float(g(4.0)) == 16.0 and library.stat().st_size > 0
