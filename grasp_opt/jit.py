"""Numba compilation for the few inner loops the planner runs thousands of times per plan.

:func:`compiled` is ``numba.njit(cache=True, nogil=True)``: the machine code is cached on disk (next to the
module, or in the user's cache directory, or ``NUMBA_CACHE_DIR``), so only the first run on a machine
compiles; later processes load it on the first call. Where no cache location is
writable (a read-only install with no writable home), it compiles in each process instead of failing.
:func:`grasp_opt.warm_up.warm_up` makes the first calls of every compiled loop on tiny inputs;
:class:`grasp_opt.GraspPlanner` calls it when it is made, so that no plan's timings include the loading.
"""

from __future__ import annotations

import warnings

import numba

__all__ = ["compiled"]


def compiled(fn):
    """``fn`` compiled in nopython mode, cached on disk where a cache location is writable."""
    try:
        return numba.njit(cache=True, nogil=True)(fn)
    except RuntimeError as err:  # numba: "cannot cache function ...: no locator available for file ..."
        warnings.warn(
            f"grasp_opt: no writable Numba cache ({err}); {fn.__name__} compiles in each process",
            RuntimeWarning,
            stacklevel=2,
        )
        return numba.njit(cache=False, nogil=True)(fn)
