"""The one numba policy of biqs: how every kernel is compiled, cached and given a force law.

Every compiled function of biqs is made here, with the same flags: numba's
``cache=True`` (compiled once per machine, then loaded from disk),
``error_model="numpy"`` (a division by zero gives inf or NaN, as numpy does,
instead of raising) and ``nogil``.  Two options change the code numba makes:

* ``fast=True`` lets the compiler reassociate sums and contract ``a * b + c``
  into fused multiply-adds, so that loops over samples or lanes become vector
  instructions (NaN and inf keep their meaning: no ``nnan``/``ninf`` flags);
* ``nrt=False`` compiles without numba's reference counting, for kernels that
  receive every array from their caller and allocate nothing: the atomic
  increments and decrements on each array argument and view are then saved
  (numba refuses to compile such a kernel if it allocates after all).

**Force laws.**  An isolator model writes its internal force once, as two
plain Python functions of ``(p, u, du)`` (:class:`~biqs.models.base.ForceLaw`)
that run on numpy arrays as they are and on scalars inside compiled code.  A
kernel that needs the force is written inside a *factory*, a function of the
law that defines and returns the compiled kernel; :func:`for_law` calls each
factory once per law.  numba keys its disk cache on the kernel's code and on
the objects it closes over, so each law gets its own cached kernel, and a
user's force law (:class:`~biqs.models.custom.CustomIsolator`) is compiled
once and then loaded from the cache like the built-in ones.  The factory also
closes over :func:`source_stamp` of the modules the kernel is compiled from
(its own, the law's, and those of the compiled helpers it calls), so that
editing any of them compiles the kernel again instead of loading a stale one.

**When kernels run.**  Every function that has both a numpy path and a
compiled one takes ``backend="auto" | "numpy" | "compiled"`` and asks
:func:`resolve_backend`.  ``"auto"`` runs the compiled kernels where they are
already compiled (a marker per kernel module and law, written by
:func:`warm`, says so); otherwise it runs the numpy path when that is quick
(and starts compiling the kernels in a background process, so that the next
run has them), and it compiles in the foreground, saying so once with a
:class:`~biqs.errors.CompileNotice`, when the work is too large for numpy.
Both paths give the same numbers to 1e-12 (the tests check each pair).
``biqs warmup`` compiles every kernel of :data:`KERNEL_MODULES` for every
law of :data:`biqs.models.base.LAWS`.
"""

from __future__ import annotations

import functools
import hashlib
import importlib
import importlib.metadata
import inspect
import os
import subprocess
import sys
import time
import warnings
from pathlib import Path
from typing import Any, Callable, Iterable

__all__ = ["jit", "jitable", "for_law", "source_stamp", "compiled_law", "numba", "BACKENDS",
           "check_backend", "resolve_backend", "warm", "is_warm", "KERNEL_MODULES", "cache_dir"]

#: The implementations a caller may ask for.
BACKENDS = ("auto", "numpy", "compiled")
#: ``"auto"`` takes the numpy path while the kernels are not compiled when numpy is
#: estimated to need at most this long (s).
NUMPY_BUDGET_SECONDS = 3.0
#: The modules that define compiled kernels, each with ``warm(law)`` (``law`` None for
#: its kernels that take no force law) and ``COMPILE_SECONDS``, the time its kernels take
#: to compile on a 2-core machine (for the notice).  The longest to compile come first, so
#: that the processes of a parallel warm-up end together; the sweep comes after the point
#: functions and the Newton it calls, which it then loads instead of compiling them again.
KERNEL_MODULES: tuple[str, ...] = (
    "biqs.solvers.time.rk4_kernel", "biqs.solvers.stability.floquet",
    "biqs.solvers.hb.point_kernel", "biqs.solvers.hb.amplitude",
    "biqs.solvers.paths.newton_kernel", "biqs.solvers.paths.sweep_kernel")

#: Options every compiled function of biqs is built with.
FLAGS: dict[str, Any] = {"cache": True, "error_model": "numpy", "nogil": True}
#: What ``fast=True`` adds: reassociation and fused multiply-adds (no ``nnan``, ``ninf``).
FAST_MATH = frozenset({"reassoc", "contract"})


def numba():
    """The numba module, imported on first use (``import biqs`` does not load it)."""
    import numba as nb
    return nb


def jit(function: Callable | None = None, *, fast: bool = False, nrt: bool = True,
        parallel: bool = False, inline: bool = False, cache: bool = True):
    """Compile ``function`` with the biqs policy (module docstring); usable as a decorator.

    Parameters
    ----------
    fast : bool
        Reassociation and contraction (vector instructions in loops of sums).
    nrt : bool
        Keep numba's reference counting; False for kernels that allocate nothing.
    parallel : bool
        ``numba.prange`` loops run on numba's threads.
    inline : bool
        Compiled into every caller (numba IR inlining) instead of called: for small
        functions called in the innermost loops.
    cache : bool
        Cache on disk.  False for a function that is only ever compiled into other
        kernels with their own flags (numba's cache would not tell the variants apart).
    """
    def wrap(f: Callable):
        options = dict(FLAGS, cache=cache, _nrt=nrt, parallel=parallel,
                       inline="always" if inline else "never")
        if fast:
            options["fastmath"] = set(FAST_MATH)
        return numba().njit(**options)(f)
    return wrap if function is None else wrap(function)


def jitable(function: Callable | None = None, *, inline: bool = False, nrt: bool = True):
    """``function`` made callable from compiled code, compiled into each kernel that calls it.

    The function itself is returned unchanged (numba's ``register_jitable``,
    with the biqs flags), so it still runs as Python.  The helpers of a
    :func:`for_law` kernel are made so: numba keys a kernel's disk cache on the
    pickled objects it closes over, and a compiled function (a dispatcher)
    pickles with a new identity in every process, so a kernel whose closure
    reaches one is compiled afresh every time; a plain function pickles the
    same way every time.

    Parameters
    ----------
    inline : bool
        Compiled into the caller's code (numba IR inlining) instead of called.
    nrt : bool
        Keep numba's reference counting; False for helpers that allocate nothing
        (ignored when ``inline``: the caller's flags then apply).
    """
    def wrap(f: Callable) -> Callable:
        from numba.extending import register_jitable
        options = dict(error_model=FLAGS["error_model"], _nrt=nrt)
        return register_jitable(inline="always" if inline else "never", **options)(f)
    return wrap if function is None else wrap(function)


@functools.lru_cache(maxsize=None)
def compiled_law(function: Callable) -> Callable:
    """``function`` made callable from compiled code, and inlined there.

    The function itself is returned unchanged (it still runs on numpy arrays);
    numba compiles it into each kernel that calls it (``register_jitable``).
    """
    from numba.extending import register_jitable
    return register_jitable(inline="always")(function)


@functools.lru_cache(maxsize=None)
def _module_source(name: str) -> bytes:
    module = sys.modules.get(name) or importlib.import_module(name)
    try:
        return inspect.getsource(module).encode()
    except (OSError, TypeError):                # a module without a source file
        return getattr(module, "__biqs_source__", name).encode()


def source_stamp(modules: Iterable[str], extra: str = "") -> str:
    """A hash of the sources of ``modules`` (dotted names) and of ``extra`` text."""
    digest = hashlib.sha256(extra.encode())
    for name in sorted(set(modules)):
        digest.update(name.encode())
        digest.update(_module_source(name))
    return digest.hexdigest()[:16]


def _law_source(law) -> str:
    """The source text of a law's two functions (a generated law carries its own)."""
    parts = []
    for f in (law.force, law.derivatives):
        text = getattr(f, "__biqs_source__", None)
        if text is None:
            try:
                text = inspect.getsource(f)
            except (OSError, TypeError):
                text = f.__qualname__
        parts.append(text)
    return "\n".join(parts)


def for_law(*dependencies: str):
    """Decorator of a kernel factory ``factory(force, derivatives, stamp)``: one kernel per law.

    The decorated function takes a :class:`~biqs.models.base.ForceLaw` and
    returns the factory's kernel for it, built once per law (and per process);
    ``force`` and ``derivatives`` are the law's functions made callable from
    compiled code (:func:`compiled_law`), ``stamp`` the :func:`source_stamp` of the
    factory's module, the law's module and ``dependencies``.  The factory's
    kernel must mention ``stamp`` (a bare ``stamp`` statement), which puts it in
    numba's cache key.
    """
    def decorate(factory: Callable) -> Callable:
        def build(law):
            modules = {factory.__module__, *dependencies}
            modules |= {f.__module__ for f in (law.force, law.derivatives)
                        if not hasattr(f, "__biqs_source__")}
            stamp = source_stamp(modules, _law_source(law))
            return factory(compiled_law(law.force), compiled_law(law.derivatives), stamp)
        # the factory's names and docstring, on the function and on its cache (which
        # inspect.unwrap looks through)
        build.__doc__ = factory.__doc__
        build.__name__ = factory.__name__
        build.__qualname__ = factory.__qualname__
        build.__module__ = factory.__module__
        return functools.lru_cache(maxsize=None)(build)
    return decorate


# ------------------------------------------------------------------ when kernels run
def check_backend(backend: str) -> str:
    """``backend`` if it is one of :data:`BACKENDS`, else a ParameterError naming them."""
    if backend not in BACKENDS:
        from .errors import ParameterError
        raise ParameterError(f"backend must be one of {', '.join(BACKENDS)}, got {backend!r}",
                             field="backend", value=backend, limit=BACKENDS)
    return backend


def cache_dir() -> Path:
    """Where biqs keeps its compile markers: ``$BIQS_CACHE_DIR``, else ``~/.cache/biqs``."""
    root = os.environ.get("BIQS_CACHE_DIR") or os.path.join(
        os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache"),
        "biqs")
    return Path(root)


@functools.lru_cache(maxsize=None)
def _marker_name(module: str, law) -> str:
    """The name of ``module``'s marker for ``law``: a hash of sources and versions, fixed
    within a process (found once per process: it reads the sources)."""
    mod = importlib.import_module(module)
    names = [module] + ([] if law is None else [f.__module__ for f in (law.force, law.derivatives)
                                                 if not hasattr(f, "__biqs_source__")])
    nb_version = importlib.metadata.version("numba")
    key = source_stamp(names, "|".join([
        "" if law is None else _law_source(law), nb_version, sys.version,
        str(getattr(mod, "__file__", ""))]))
    name = "none" if law is None else law.name
    return f"{module}-{name}-{key}"


def _marker(module: str, law) -> Path:
    """The marker file saying that ``module``'s kernels for ``law`` are compiled and cached."""
    return cache_dir() / "compiled" / _marker_name(module, law)


def is_warm(module: str, law=None) -> bool:
    """Whether ``module``'s kernels for ``law`` have been compiled (and cached) on this machine."""
    try:
        return _marker(module, law).exists()
    except OSError:
        return False


def warm(module: str, law=None) -> float:
    """Compile (or load) ``module``'s kernels for ``law`` and mark them; the seconds it took."""
    from .errors import CompileNotice

    start = time.perf_counter()
    with warnings.catch_warnings():          # compiling is what was asked: no notice of it
        warnings.simplefilter("ignore", CompileNotice)
        importlib.import_module(module).warm(law)
    seconds = time.perf_counter() - start
    try:
        marker = _marker(module, law)
        marker.parent.mkdir(parents=True, exist_ok=True)
        marker.write_text(f"{seconds:.3f}\n")
    except OSError:                       # an unwritable cache: kernels still work
        pass
    return seconds


_announced: set[tuple[str, str]] = set()


def resolve_backend(backend: str, module: str, law=None, *, numpy_seconds: float | None = None,
                    what: str = "kernels", covered: bool = True) -> str:
    """``"numpy"`` or ``"compiled"`` for a request ``backend`` (module docstring).

    Parameters
    ----------
    backend : {"auto", "numpy", "compiled"}
    module : str
        The kernel module the compiled path runs (one of :data:`KERNEL_MODULES`).
    law : ForceLaw, optional
        The model's law (None for kernels without one).
    numpy_seconds : float, optional
        The numpy path's estimated run time; None: quick.
    what : str
        What the kernels do, for the notice.
    covered : bool
        Whether the module's ``warm(law)`` compiles the variant this call runs
        (False, for instance, for a constants count outside the law's
        :attr:`~biqs.models.base.ForceLaw.sizes`): if not, the marker does not
        say it is compiled.
    """
    check_backend(backend)
    warm_already = covered and is_warm(module, law)
    if backend != "auto":
        if backend == "compiled" and not warm_already:
            _announce(module, law, what)
        return backend
    if warm_already:
        return "compiled"
    if numpy_seconds is None or numpy_seconds <= NUMPY_BUDGET_SECONDS:
        start_background_warmup()
        return "numpy"
    _announce(module, law, what)
    return "compiled"


def _announce(module: str, law, what: str) -> None:
    key = (module, "" if law is None else law.name)
    if key in _announced:
        return
    _announced.add(key)
    seconds = getattr(importlib.import_module(module), "COMPILE_SECONDS", None)
    about = f" (about {seconds:.0f} s, once per machine)" if seconds else " (once per machine)"
    from .errors import CompileNotice
    warnings.warn(f"compiling the {what}{'' if law is None else ' for ' + law.name}{about}; "
                  "`biqs warmup` compiles every kernel ahead", CompileNotice, stacklevel=3)


def background_enabled() -> bool:
    """Whether ``"auto"`` may start a background compile (``BIQS_BACKGROUND_COMPILE=0``: no)."""
    return os.environ.get("BIQS_BACKGROUND_COMPILE", "1") not in ("0", "", "no", "false")


_background_started = False


def start_background_warmup() -> None:
    """Start ``biqs warmup`` in a detached process, once per process (a lock in it keeps
    two from running at once)."""
    global _background_started
    if _background_started or not background_enabled():
        return
    _background_started = True
    try:
        subprocess.Popen([sys.executable, "-m", "biqs", "warmup", "--background"],
                         stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL,
                         stderr=subprocess.DEVNULL, start_new_session=True)
    except OSError:                      # cannot start a process: the numpy path still works
        pass
