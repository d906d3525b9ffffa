"""Compiled evaluation (compiled.py): the same values to the bit, compiled once per function
and reused from disk, compiled once when two ask at once, and the virtual machine whenever
compiling is off or anything on the way fails. The suite runs with compiling off
(conftest.py); these tests switch it on with their own cache folder."""

import re
import shutil
import signal
import subprocess
import sys
import threading
import time
import warnings

import casadi as ca
import numpy as np
import pytest

from optigait import compiled as comp
from optigait.cache import CACHE_ENV, seal_problem, write_seal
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
    with pytest.warns(UserWarning, match="is not the file that was written"):
        g = comp.compiled([f])[0]
    assert not g.is_a("SXFunction") and float(g(4.0)) == 16.0 and library.stat().st_size > 0


# ------------------------------------------------------------ a library is loaded only when it is still its function's
@pytest.fixture(scope="module")
def pristine(tmp_path_factory):
    """Sealed libraries compiled once for the tests that damage copies of them: the square and
    the cube in one folder, each of _wrong_square's functions in a folder of its own."""
    root = tmp_path_factory.mktemp("pristine")
    x = ca.SX.sym("x")
    with pytest.MonkeyPatch.context() as mp:
        mp.setenv(comp.COMPILE_ENV, "1")
        mp.delenv(comp.COMPILER_ENV, raising=False)
        comp.compiled([_square(), ca.Function("cube", [x], [x**3])], folder=root / "good")
        for kind in WRONG:
            comp.compiled([_wrong_square(kind)], folder=root / kind)
    return root


def _sealed_square(compiling, pristine):
    """The square's sealed library in this test's cache (a copy: a path this process has not
    loaded, which dlopen would hand back from memory), and the cube's."""
    compiling.mkdir(parents=True)
    for p in (pristine / "good").iterdir():
        if p.suffix in (".so", ".json"):
            shutil.copy(p, compiling / p.name)
    (library,) = compiling.glob("sq_*.so")
    (cube,) = compiling.glob("cube_*.so")
    return library, cube


def _rewrite(path, data: bytes) -> None:
    """New contents under the old name (a new file: the test process may still map the old one)."""
    path.unlink()
    path.write_bytes(data)


def _cut_short(library, other):
    _rewrite(library, library.read_bytes()[: library.stat().st_size // 2])  # SIGBUS when loaded


def _changed_bytes(library, other):
    data = bytearray(library.read_bytes())
    middle = slice(len(data) // 2, len(data) // 2 + 200)
    data[middle] = bytes(b ^ 0xFF for b in data[middle])  # every bit of 200 bytes: SIGSEGV when loaded
    _rewrite(library, bytes(data))


def _other_library(library, other):
    _rewrite(library, other.read_bytes())  # its own digest file stays


def _other_library_and_digest(library, other):
    _rewrite(library, other.read_bytes())
    shutil.copy(other.with_suffix(".json"), library.with_suffix(".json"))


def _digest_removed(library, other):
    library.with_suffix(".json").unlink()


@pytest.mark.parametrize("damage, why", [
    (_cut_short, "sq_.*so is not the file that was written"),
    (_changed_bytes, "sq_.*so is not the file that was written"),
    (_other_library, "sq_.*so is not the file that was written"),
    (_other_library_and_digest, "says made for .*cube_.*, not for .*sq_"),
    (_digest_removed, r"no sq_.*\.json \(the digests of sq_.*\.so\)"),
])
def test_a_damaged_library_is_compiled_again_with_one_warning(compiling, pristine, damage, why):
    library, other = _sealed_square(compiling, pristine)
    damage(library, other)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        g = comp.compiled([_square()])[0]
    assert len(caught) == 1 and re.search(why + ".*; compiling it again", str(caught[0].message)), [str(w.message) for w in caught]
    assert not g.is_a("SXFunction") and [float(g(v)) for v in (3.0, -0.5)] == [9.0, 0.25]
    assert seal_problem(library.with_suffix(".json"), {"function": "sq", "job": library.stem}, [library]) is None


WRONG = ("values", "sparsity", "signature")


def _wrong_square(kind: str) -> ca.Function:
    """A function named as the square that is not it: another mesh's constants, another
    input's size, other inputs."""
    x, y, z = ca.SX.sym("x"), ca.SX.sym("y", 2), ca.SX.sym("z")
    return {
        "values": ca.Function("sq", [x], [2.0 * x * x]),
        "sparsity": ca.Function("sq", [y], [y * y]),
        "signature": ca.Function("sq", [x, z], [x * z]),
    }[kind]


@pytest.mark.parametrize("kind, why", [
    ("values", "output o0 at a fixed input differs"),
    ("sparsity", "input i0 has another sparsity pattern"),
    ("signature", r"inputs and outputs \['i0', 'i1'\]"),
])
def test_a_library_sealed_for_the_function_but_not_it_is_compiled_again(compiling, pristine, kind, why):
    """A digest file rewritten to match (or a cache folder filled by hand): the library is
    still checked once loaded, against the function it replaces."""
    library, _ = _sealed_square(compiling, pristine)
    (wrong,) = (pristine / kind).glob("sq_*.so")
    _rewrite(library, wrong.read_bytes())
    write_seal(library.with_suffix(".json"), {"function": "sq", "job": library.stem}, [library])
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        g = comp.compiled([_square()])[0]
    assert len(caught) == 1 and re.search(why + ".*; compiling it again", str(caught[0].message)), [str(w.message) for w in caught]
    assert not g.is_a("SXFunction") and float(g(3.0)) == 9.0


def test_a_compiler_that_makes_another_function_is_not_trusted(compiling, tmp_path, monkeypatch):
    """Compiled again and still not the function (a compiler that rounds otherwise or builds
    something else): the virtual machine, one warning for each try."""
    source = ca.CodeGenerator("wrong.c", comp.CODEGEN_OPTIONS)
    source.add(_wrong_square("values"))
    source.generate(str(tmp_path) + "/")
    gcc = shutil.which(comp.DEFAULT_COMPILER)
    monkeypatch.setenv(comp.COMPILER_ENV, _script(tmp_path / "cc", (
        f'case "$*" in *-o*) ;; *) exec {gcc} "$@";; esac\n'
        'while [ $# -gt 0 ]; do [ "$1" = -o ] && out=$2; shift; done\n'
        f'exec {gcc} -fPIC -shared {tmp_path / "wrong.c"} -o "$out" -lm'
    )))
    f = _square()
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        g = comp.compiled([f])[0]
    said = [str(w.message) for w in caught]
    assert g is f and len(said) == 2, said
    assert "differs" in said[0] and said[0].endswith("compiling it again")
    assert "compiled again: still" in said[1] and said[1].endswith("evaluating it in CasADi's virtual machine")
    assert not list(compiling.glob("sq_*.so")) and not list(compiling.glob("sq_*.json"))


def test_a_build_folder_left_by_a_killed_process_is_cleared_when_the_job_is_compiled(compiling, pristine):
    library, _ = _sealed_square(compiling, pristine)
    library.with_suffix(".json").unlink()
    library.unlink()  # as kill -9 mid-compile leaves it: no library, a build folder
    (library.with_suffix(".build") / "half.o").parent.mkdir()
    (library.with_suffix(".build") / "half.o").write_bytes(b"\0" * 100)
    assert float(comp.compiled([_square()])[0](3.0)) == 9.0
    assert not library.with_suffix(".build").exists()


# ------------------------------------------------------------ SIGTERM stops as Ctrl-C does
SLOW_COMPILE = """
import sys
import casadi as ca
from optigait import cli, compiled

def compile_square(args):
    x = ca.SX.sym("x")
    compiled.compiled([ca.Function("sq", [x], [x * x])], progress=sys.stderr)
    return 0

cli.cmd_terms = compile_square  # the real command line, compiling a small function
sys.exit(cli.main(["terms"]))
"""


def _alive(pid: int) -> bool:
    try:
        with open(f"/proc/{pid}/stat") as fh:
            return fh.read().rsplit(")", 1)[1].split()[0] != "Z"  # a zombie has ended
    except FileNotFoundError:
        return False


def test_sigterm_while_compiling_stops_the_compiler_and_leaves_no_build_folder(compiling, tmp_path, monkeypatch):
    pids = tmp_path / "pids"
    # a compiler that, compiling, starts a process of its own (as gcc starts cc1 and as) and takes its time
    slow = f'case "$*" in *-o*) sleep 60 & echo $$ $! > {pids}.tmp; mv {pids}.tmp {pids}; wait;; esac'
    monkeypatch.setenv(comp.COMPILER_ENV, _script(tmp_path / "cc", slow))
    p = subprocess.Popen([sys.executable, "-c", SLOW_COMPILE], stderr=subprocess.PIPE, text=True)
    try:
        deadline = time.monotonic() + 60
        while not pids.exists() and time.monotonic() < deadline and p.poll() is None:
            time.sleep(0.05)
        assert pids.exists() and list(compiling.glob("*.build")), "no compile under way: the test proves nothing"
        p.send_signal(signal.SIGTERM)
        err = p.stderr.read()
        assert p.wait(timeout=30) == 130, err
    finally:
        p.kill()
        p.wait()
    assert err.strip().splitlines()[-1] == "optigait terms: interrupted" and "Traceback" not in err, err
    assert not any(_alive(int(pid)) for pid in pids.read_text().split())
    assert not list(compiling.glob("*.build")) and not list(compiling.glob("*.so"))
