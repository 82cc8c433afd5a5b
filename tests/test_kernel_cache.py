"""Compiled kernels never outlive an edit of a kernel they call (sim.kernel_cache).

numba's default cache checks only the defining file, so a caller compiled against an old callee was
loaded again after the callee changed; the first test shows that trap on a two-module package, the
second that naming the cache by the sources' hash removes it."""

from __future__ import annotations

import os
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

from sim.kernel_cache import sources_digest

REPO = Path(__file__).resolve().parent.parent

INIT_HASHED = """
from pathlib import Path
from sim.kernel_cache import use_cache_for
use_cache_for(Path(__file__).parent)
"""


def _package(root: Path, init: str) -> Path:
    pkg = root / "kernels_pkg"
    pkg.mkdir()
    (pkg / "__init__.py").write_text(init)
    (pkg / "callee.py").write_text("from numba import njit\n\n@njit(cache=True)\ndef f():\n    return 1\n")
    (pkg / "caller.py").write_text(textwrap.dedent("""
        from numba import njit
        from kernels_pkg.callee import f

        @njit(cache=True)
        def g():
            return f() + 10
        """))
    return pkg


def _run(root: Path, cache_home: Path) -> int:
    env = dict(os.environ, PYTHONPATH=f"{root}{os.pathsep}{REPO}", XDG_CACHE_HOME=str(cache_home))
    for name in ("NUMBA_CACHE_DIR", "HILLCLIMB_NUMBA_BASE", "NUMBA_DISABLE_JIT"):
        env.pop(name, None)
    out = subprocess.run([sys.executable, "-c", "from kernels_pkg.caller import g; print(g())"],
                         env=env, capture_output=True, text=True, check=True, cwd=root)
    return int(out.stdout.strip())


def _edit_callee(pkg: Path) -> None:
    (pkg / "callee.py").write_text("from numba import njit\n\n@njit(cache=True)\ndef f():\n    return 2\n")


@pytest.mark.skipif(os.environ.get("NUMBA_DISABLE_JIT") == "1", reason="numba JIT disabled")
def test_numba_default_cache_keeps_a_stale_caller(tmp_path: Path) -> None:
    pkg = _package(tmp_path, "")
    assert _run(tmp_path, tmp_path / "cache") == 11
    _edit_callee(pkg)
    assert _run(tmp_path, tmp_path / "cache") == 11  # the trap: the caller still runs the old callee


@pytest.mark.skipif(os.environ.get("NUMBA_DISABLE_JIT") == "1", reason="numba JIT disabled")
def test_hashed_cache_recompiles_the_caller_after_a_callee_edit(tmp_path: Path) -> None:
    pkg = _package(tmp_path, INIT_HASHED)
    cache_home = tmp_path / "cache"
    base = cache_home / "hillclimb" / "numba"
    old = base / sources_digest(pkg)
    assert _run(tmp_path, cache_home) == 11
    assert _run(tmp_path, cache_home) == 11  # a second run loads the cache
    assert any(old.rglob("*.nbi"))  # numba cached the two kernels in the package's hash directory
    _edit_callee(pkg)
    new = base / sources_digest(pkg)
    assert new != old
    assert _run(tmp_path, cache_home) == 12
    assert any(new.rglob("*.nbi")) and any(old.rglob("*.nbi"))  # the old one stays for another checkout


def test_digest_follows_content_not_time(tmp_path: Path) -> None:
    pkg = _package(tmp_path, INIT_HASHED)
    before = sources_digest(pkg)
    os.utime(pkg / "callee.py", (1, 1))
    assert sources_digest(pkg) == before
    _edit_callee(pkg)
    assert sources_digest(pkg) != before
