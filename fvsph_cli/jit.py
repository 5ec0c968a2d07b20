"""`threaded_jit`: a parallel Numba function with a serial twin that a one-thread run calls.

A run on one thread (`threads.py`: every case under SERIAL_BELOW particles, and any run given
--threads 1) gains nothing from a `prange` loop and pays for it twice: Numba compiles a
parallel function's loops into gufuncs, about 1.5 times as long as the same function compiled
serially (the 1D slab's first run with an empty cache: 27.1 s, 19.1 of them compiling the
parallel functions; with every function serial, 17.8 s), and every call enters a parallel
region (the workers woken and joined) for loops of a few hundred particles. So each
`@threaded_jit` function is two: `@njit(cache=True, parallel=True)` and the same code
compiled with `prange` a plain `range`, each compiled the first time a run with its thread
count calls it. Every parallel loop here writes only its own iteration's
entries (no floating-point reductions across iterations), so the two give the same bits: the
regression matrix, recorded with the parallel code, runs its reduced cases on one thread.

Only Python calls go through the switch. A parallel function called from other Numba code
(`fvsph._coupled_sweep`) stays a plain dispatcher; the serial twin of its caller calls its
serial twin (`serial_twin`).
"""

from __future__ import annotations

import functools
import types
from collections.abc import Callable

from numba import njit
from numba.core.dispatcher import Dispatcher

from fvsph_cli import threads

SERIAL_SUFFIX = "__serial"  # the twin's qualified name: its own entry in Numba's cache
_TWINS: dict[int, Dispatcher] = {}  # id(py_func) -> its serial twin


def serial_twin(fn: Callable) -> Dispatcher:
    """`fn` (a Python function or a dispatcher's) compiled serially, with every parallel
    dispatcher it names replaced by that one's serial twin. Built at the first call, when the
    function's module is complete (its namespace is copied then)."""
    fn = getattr(fn, "py_func", fn)
    twin = _TWINS.get(id(fn))
    if twin is None:
        namespace = dict(fn.__globals__)
        for name in fn.__code__.co_names:
            value = namespace.get(name)
            if isinstance(value, Dispatcher) and value.targetoptions.get("parallel"):
                namespace[name] = serial_twin(value.py_func)
        copy = types.FunctionType(fn.__code__, namespace, fn.__name__, fn.__defaults__,
                                  fn.__closure__)  # fmt: skip
        copy.__qualname__ = fn.__qualname__ + SERIAL_SUFFIX
        copy.__module__ = fn.__module__
        copy.__doc__ = fn.__doc__
        twin = _TWINS[id(fn)] = njit(cache=True)(copy)
    return twin


class ThreadedFunction:
    """A parallel dispatcher and its serial twin; a call goes to the twin when the run has
    one thread (`threads.one_thread`)."""

    def __init__(self, fn: Callable):
        functools.update_wrapper(self, fn)
        self.py_func = fn
        self.parallel = njit(cache=True, parallel=True)(fn)
        self._serial: Dispatcher | None = None

    @property
    def serial(self) -> Dispatcher:
        if self._serial is None:  # at the first call: the module is complete by then
            self._serial = serial_twin(self.py_func)
        return self._serial

    def __call__(self, *args, **kwargs):
        if threads.one_thread():
            return self.serial(*args, **kwargs)
        return self.parallel(*args, **kwargs)


def threaded_variant(fn: Callable, suffix: str, **names) -> ThreadedFunction:
    """A threaded function of `fn`'s code with the module globals `names` replaced, under its
    own cache name (fn's qualified name + "__" + suffix): for a pass whose callee a run fixes
    (the force pass's pair terms per pressure form), so that a run compiles only the variant
    it calls. fn's module must hold everything fn names when this is called (its namespace
    is copied then)."""
    namespace = dict(fn.__globals__)
    namespace.update(names)
    copy = types.FunctionType(fn.__code__, namespace, fn.__name__, fn.__defaults__,
                              fn.__closure__)  # fmt: skip
    copy.__qualname__ = f"{fn.__qualname__}__{suffix}"
    copy.__module__ = fn.__module__
    copy.__doc__ = fn.__doc__
    return ThreadedFunction(copy)


def threaded_jit(fn: Callable) -> ThreadedFunction:
    """@njit(cache=True, parallel=True) with a serial twin for one-thread runs."""
    return ThreadedFunction(fn)
