"""All Numba JIT options of the package live here.

``fastmath`` is restricted to flags that keep NaN and infinity semantics: the blow-up checks
in :mod:`isph.diagnostics` rely on ``isfinite`` working inside kernels.
"""
import numba

FASTMATH = {"nsz", "arcp", "contract", "afn", "reassoc"}

serial = numba.njit(cache=True, fastmath=FASTMATH, error_model="numpy")
parallel = numba.njit(cache=True, fastmath=FASTMATH, error_model="numpy", parallel=True)
prange = numba.prange


def set_threads(n: int | None) -> int:
    """Limit Numba's thread pool to ``n`` threads (None: leave as is); returns the count in use."""
    if n is not None:
        numba.set_num_threads(max(1, min(int(n), numba.config.NUMBA_NUM_THREADS)))
    return numba.get_num_threads()
