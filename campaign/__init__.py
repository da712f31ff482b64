"""campaign: speed-governor test campaigns for hydroelectric generating units."""

import os as _os
import sys as _sys

__version__ = "0.1.0"


def _numba_cache_dir() -> str:
    """Where numba keeps the compiled simulator: the user's cache folder, never the package.

    An installed package is pip's: files written into it at run time are not in pip's record,
    survive an uninstall and shadow the next install. ``NUMBA_CACHE_DIR`` set by the user
    wins; otherwise ``<user cache dir>/campaign/numba`` (``~/.cache`` on Linux).
    """
    from platformdirs import user_cache_dir

    return _os.path.join(user_cache_dir("campaign", appauthor=False), "numba")


if not _os.environ.get("NUMBA_CACHE_DIR"):
    _os.environ["NUMBA_CACHE_DIR"] = _numba_cache_dir()
    if "numba" in _sys.modules:  # numba imported first: its configuration is already read
        _sys.modules["numba"].config.CACHE_DIR = _os.environ["NUMBA_CACHE_DIR"]
