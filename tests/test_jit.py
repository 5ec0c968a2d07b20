"""`jit.threaded_jit`: a one-thread run calls the serial twins, which give the parallel code's
bits, and no serial run reaches parallel code."""

import ast
import json
from pathlib import Path

import h5py
import numba
import numpy as np
import pytest

from fvsph_cli import jit, threads
from fvsph_cli.solver import evaluate
from fvsph_cli.warmup import run_scene

PACKAGE = Path(jit.__file__).parent


def _jitted_functions():
    """(file, function node, decorator text) of every Numba function of the package."""
    for path in sorted(PACKAGE.rglob("*.py")):
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.FunctionDef):
                for decorator in node.decorator_list:
                    text = ast.unparse(decorator)
                    if "njit" in text or "threaded_jit" in text:
                        yield path, node, text


def test_parallel_code_is_called_only_by_threaded_functions():
    """A plain parallel dispatcher called from a plain @njit function would compile (and run)
    its parallel loops in a one-thread run; called from a threaded_jit function, the serial
    twin calls its twin."""
    functions = list(_jitted_functions())
    parallel = {node.name for _, node, text in functions if "parallel=True" in text}
    threaded = {node.name for _, node, text in functions if text == "threaded_jit"}
    assert len(threaded) > 30 and parallel == {"_coupled_sweep"}
    wrong = []
    for path, node, text in functions:
        for call in ast.walk(node):
            if not isinstance(call, ast.Call):
                continue
            name = getattr(call.func, "id", getattr(call.func, "attr", None))
            if name in threaded:  # a ThreadedFunction cannot be called from Numba code
                wrong.append(f"{path.name}:{node.name} calls {name}")
            if name in parallel and text != "threaded_jit":
                wrong.append(f"{path.name}:{node.name} ({text}) calls {name}")
    assert not wrong


def test_the_twin_is_the_same_code_under_its_own_cache_name():
    from fvsph_cli.methods import fvsph

    twin = fvsph.solve_coupled_density.serial
    assert twin.py_func.__code__ is fvsph.solve_coupled_density.py_func.__code__
    assert twin.py_func.__qualname__ == "solve_coupled_density" + jit.SERIAL_SUFFIX
    assert not twin.targetoptions.get("parallel")
    sweep = twin.py_func.__globals__["_coupled_sweep"]  # its parallel callee: the twin too
    assert sweep is jit.serial_twin(fvsph._coupled_sweep)
    assert not sweep.targetoptions.get("parallel")
    assert fvsph.__dict__["_coupled_sweep"].targetoptions.get("parallel")  # module unchanged


def test_a_variant_is_the_same_code_with_its_callee_replaced_under_its_own_cache_name():
    """`jit.threaded_variant`: the force pass per pressure form compiles one term loop."""
    from fvsph_cli.methods import pairs

    mean_h, own_h = pairs._FORCE_PASSES
    for variant, terms, suffix in ((mean_h, pairs._mean_h_terms, "mean_h"),
                                   (own_h, pairs._own_h_terms, "own_h")):  # fmt: skip
        assert variant.py_func.__code__ is pairs._force_pass.__code__
        assert variant.py_func.__qualname__ == f"_force_pass__{suffix}"
        assert variant.py_func.__globals__["_force_terms"] is terms
        twin = variant.serial  # its serial twin keeps the replaced callee
        assert twin.py_func.__qualname__ == f"_force_pass__{suffix}" + jit.SERIAL_SUFFIX
        assert twin.py_func.__globals__["_force_terms"] is terms
    assert pairs._force_terms is None  # the module itself unchanged


@pytest.mark.parametrize("running, twin", [(1, "serial"), (2, "parallel")])
def test_the_thread_count_picks_the_twin(monkeypatch, running, twin):
    monkeypatch.setattr(threads, "_running", running)
    src = np.arange(5.0)
    dst = np.zeros(5)
    other = "parallel" if twin == "serial" else "serial"
    before = len(getattr(evaluate._scale, other).signatures)
    evaluate._scale(5, src, 3.0, dst)
    assert np.array_equal(dst, 3.0 * src)
    assert getattr(evaluate._scale, twin).signatures
    assert len(getattr(evaluate._scale, other).signatures) == before


def _final(folder: Path) -> dict:
    last = sorted((folder / "snapshots").glob("snap_*.h5"))[-1]
    with h5py.File(last, "r") as f:
        return {name: f["particles"][name][...] for name in f["particles"]}


def _run(monkeypatch, name: str, running: int, folder: Path) -> dict:
    """Scene `name` of fvsph warmup with `running` threads' code (the parallel code on as
    many threads as Numba has, at most `running`)."""
    folder.mkdir()
    with monkeypatch.context() as m:
        m.setattr(threads, "_fixed", running)
        m.setattr(threads, "_running", running)
        previous = numba.get_num_threads()
        numba.set_num_threads(min(running, numba.config.NUMBA_NUM_THREADS))
        try:
            run_scene(name, "fvsph", folder)
        finally:
            numba.set_num_threads(previous)
    out = folder / f"{name}-fvsph"
    assert json.loads((out / "summary.json").read_text())["steps"] > 0
    return _final(out)


# the quarter block with mirrors: the search's images, the 3D passes (make test); r-z and
# the solids' passes compile their parallel code only here and in big runs (slow)
SCENES = [
    "3d",
    pytest.param("rz", marks=pytest.mark.slow),
    pytest.param("rz-metal", marks=pytest.mark.slow),
    pytest.param("3d-metal", marks=pytest.mark.slow),
]


@pytest.mark.parametrize("name", SCENES)
def test_serial_and_parallel_runs_give_the_same_bits(monkeypatch, tmp_path, name):
    serial = _run(monkeypatch, name, 1, tmp_path / "serial")
    parallel = _run(monkeypatch, name, 2, tmp_path / "parallel")
    assert sorted(serial) == sorted(parallel)
    different = [k for k in serial if not np.array_equal(serial[k], parallel[k], equal_nan=True)]
    assert not different
