"""Compiled kernels: numba's ``njit`` with an on-disk cache in the user's cache directory.

The solver's compiled kernels (:mod:`solver.triangular`, and every module that needs a loop numpy
cannot vectorise) are decorated with :func:`compiled`. They are used only from
:data:`COMPILED_FROM` generalised coordinates on (this module imports numba only when
:func:`compiled` is called, i.e. when a kernel module is imported): importing numba and loading the kernels costs
≈ 0.8 s once per process, more than a small model's whole run (the paper example solves in
≈ 0.2 s), so small models never import this module.
"""
from __future__ import annotations

import os
import sys

#: Models from this many generalised coordinates (bridge DOFs) on use the compiled kernels: the
#: factor's substitutions (:class:`solver.triangular.TriangularFactor`; per solve faster at every
#: size measured, 10³–10⁵ DOFs, 1.3–2× for one vector, 1.2–2.4× for blocks of 8), one solve per step,
#: K·u of fine meshes, the recorder's envelopes. A process pays ≈ 0.8 s to import numba and load the
#: cached kernels (≈ 0.8 s more the first time, to compile them) against a saving of ≈ 2·10⁻⁸ s per
#: DOF and solve: from 3·10⁴ DOFs a run of a few hundred steps gains more than that. Read it at call
#: time (tests move it).
COMPILED_FROM = 30_000
#: Runs of this many time steps or more step in blocks of compiled steps (:mod:`solver.step_kernels`)
#: when their model allows it (bilateral contact, a full bridge model storing its whole track
#: flexibility); callers that run many cases (a sweep) may ask for it on shorter runs. A step of a
#: small model costs ≈ 0.2 ms in Python and ≈ 0.02–0.05 ms compiled (the paper example), against the
#: ≈ 1 s of importing numba and loading the kernels once per process: repaid from a few thousand
#: steps. Read at call time (tests move it).
COMPILED_STEPS_FROM = 5_000


def cache_dir() -> str:
    """The per-user cache directory of the compiled kernels: ``vtsi/numba`` under
    %LOCALAPPDATA% (Windows), ~/Library/Caches (macOS), $XDG_CACHE_HOME or ~/.cache (others)."""
    if sys.platform == "win32":
        base = os.environ.get("LOCALAPPDATA") or os.path.expanduser(r"~\AppData\Local")
    elif sys.platform == "darwin":
        base = os.path.expanduser("~/Library/Caches")
    else:
        base = os.environ.get("XDG_CACHE_HOME") or os.path.expanduser("~/.cache")
    return os.path.join(base, "vtsi", "numba")


def _writable(path: str) -> bool:
    try:
        os.makedirs(path, exist_ok=True)
    except OSError:
        return False
    return os.access(path, os.W_OK)


def compiled(signature: str):
    """``numba.njit`` for the one ``signature``, compiled (or loaded) when this module is imported, so that
    the cost falls in a run's set-up and not in its first step; cached on disk in numba's
    ``CACHE_DIR`` if the user set one, else in :func:`cache_dir`. numba picks a function's cache
    location when it is decorated and, when that location is not writable, falls back to the
    source's ``__pycache__``; so the directory is set for the decoration only, and caching is off
    when it cannot be written."""
    import numba
    from numba.core import config as numba_config

    def decorate(func):
        saved = numba_config.CACHE_DIR
        target = saved or cache_dir()
        if not _writable(target):
            return numba.njit(signature, cache=False)(func)
        numba_config.CACHE_DIR = target
        try:
            return numba.njit(signature, cache=True)(func)
        finally:
            numba_config.CACHE_DIR = saved
    return decorate
