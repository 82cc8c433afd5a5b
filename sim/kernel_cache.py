"""Where numba caches the compiled kernels: a directory named by the hash of the kernels' sources.

numba's own cache (``__pycache__`` next to each source) checks only the file that defines a kernel,
so after an edit of a kernel that another module's kernel *calls* (``sim/kinematics.py`` called by
``sim/engine.py``, ``sim.engine.advance`` called by ``generator/controller.py``) the caller's stale
machine code was loaded and the run silently used the old physics. Here every package that defines
kernels names its cache directory by a hash of all the ``.py`` files its kernels can reach, so any
edit of any of them is a new, empty directory: no stale code can be loaded, with no step by hand.

The base directory is ``$NUMBA_CACHE_DIR`` if the user set it, else ``$XDG_CACHE_HOME/hillclimb/numba``
(``~/.cache/hillclimb/numba``); the few most recent hash directories are kept, older ones removed.
"""

from __future__ import annotations

import hashlib
import os
import shutil
import sys
import time
from pathlib import Path

#: hash directories always kept under the base (e.g. checkouts at different commits), and the age after
#: which the others are removed (a directory still in use by a running sweep is never that old)
KEEP = 4
STALE_DAYS = 7
_ENV = "HILLCLIMB_NUMBA_BASE"


def _base() -> Path:
    user = os.environ.get(_ENV) or os.environ.get("NUMBA_CACHE_DIR")
    if user:
        return Path(user)
    xdg = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(xdg) / "hillclimb" / "numba"


def sources_digest(*packages: Path) -> str:
    """sha256 (first 16 hex digits) of every ``.py`` file under ``packages``, by relative path."""
    digest = hashlib.sha256()
    for package in packages:
        for path in sorted(package.rglob("*.py")):
            digest.update(f"{package.name}/{path.relative_to(package).as_posix()}\0".encode())
            digest.update(path.read_bytes())
            digest.update(b"\0")
    return digest.hexdigest()[:16]


def _prune(base: Path, keep: Path) -> None:
    try:
        others = sorted((p for p in base.iterdir() if p.is_dir() and p != keep),
                        key=lambda p: p.stat().st_mtime, reverse=True)
    except OSError:
        return
    limit = time.time() - STALE_DAYS * 86400
    for old in others[KEEP - 1:]:
        if old.stat().st_mtime < limit:
            shutil.rmtree(old, ignore_errors=True)  # another process may be removing it too


def use_cache_for(*packages: Path) -> Path:
    """Point numba's cache at the directory of these packages' sources; call it in a package's
    ``__init__`` before any of its kernels is defined (numba fixes a kernel's cache path when it is
    decorated). Returns the directory. An unwritable location leaves numba's setting as it was."""
    base = _base()
    target = base / sources_digest(*packages)
    try:
        target.mkdir(parents=True, exist_ok=True)
        os.utime(target)  # most recently used: kept by _prune
    except OSError:
        return Path(os.environ.get("NUMBA_CACHE_DIR", ""))
    # the user's NUMBA_CACHE_DIR becomes the base (for later calls and child processes); numba reads the
    # variable when it is imported, and its config attribute once it is
    os.environ.setdefault(_ENV, str(base))
    os.environ["NUMBA_CACHE_DIR"] = str(target)
    if "numba" in sys.modules:
        sys.modules["numba"].config.CACHE_DIR = str(target)
    _prune(base, target)
    return target
