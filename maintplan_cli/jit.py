"""What numba's on-disk cache holds: lets a stage say when a first run compiles its kernels."""

from __future__ import annotations

import os


def uncached(*dispatchers) -> bool:
    """True when some ``@njit(cache=True)`` dispatcher has no cache index on disk yet.

    That is a fresh install (or kernels changed since): its first call compiles, which takes
    seconds to tens of seconds. The index path is numba's private API, so any surprise
    there counts as cached (no message rather than a wrong one).
    """
    for d in dispatchers:
        try:
            if not os.path.exists(d._cache._cache_file._index_path):
                return True
        except AttributeError:
            return False
    return False
