"""The Windows DLL exercised under Wine: a mingw-built harness (``oi_replay.c``) loads
``libstatechart.dll`` with LoadLibrary/GetProcAddress, as CyberSim and LabVIEW do, and replays
:mod:`generator.oi_recording` recordings through ``irobotNavigationStatechartSimulation``.

Wine runs headless as root: it needs only a writable ``WINEPREFIX`` (created on first use, which takes a
few seconds) and no display for a console program; ``WINEDEBUG=-all`` silences its diagnostics. The
64-bit harness runs under Debian's ``wine64`` (``/usr/lib/wine/wine64``), the 32-bit one under ``wine``
with ``wine32:i386`` (i386 multiarch) installed — see ``scripts/bootstrap.sh``.
"""

from __future__ import annotations

import hashlib
import os
import shutil
import subprocess
import tempfile
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from generator.build import MINGW, WARNINGS, cache_root, compile_error, compiler_version, require_tool
from generator.oi_recording import read_results, write_ticks
from hillclimb.errors import BuildError, HillclimbError

HARNESS = Path(__file__).resolve().parent / "oi_replay.c"
#: where Debian puts the loaders (only ``wine`` is on PATH; it picks wine32 when that is installed)
_LOADERS = {"windows": ("wine64", "/usr/lib/wine/wine64"), "windows32": ("/usr/lib/wine/wine",)}


class WineError(HillclimbError):
    """Wine is missing, or the harness failed under it."""


def wine_loader(target: str) -> str | None:
    """Path of the Wine loader that runs ``target``'s executables (``windows``: 64-bit, ``windows32``:
    32-bit), or ``None`` when that Wine is not installed."""
    for name in _LOADERS[target]:
        path = shutil.which(name) if "/" not in name else (name if os.access(name, os.X_OK) else None)
        if path is not None:
            return path
    return None


def build_harness(target: str, cache_dir: Path | None = None) -> Path:
    """Compile ``oi_replay.c`` with the target's mingw gcc (cached by source and compiler version).

    :raises BuildError: the compiler is missing or fails.
    """
    if target not in MINGW:
        raise BuildError(f"the harness is a Windows program; target {target!r} is not 'windows' or "
                         "'windows32'", field="target")
    cc = MINGW[target][0]
    source = HARNESS.read_bytes()
    key = hashlib.sha256(source + compiler_version(cc).encode() + cc.encode()).hexdigest()[:24]
    exe = (Path(cache_dir) if cache_dir is not None else cache_root()) / f"oi_replay-{key}" / "oi_replay.exe"
    if exe.is_file():
        return exe
    exe.parent.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory(dir=exe.parent) as tmp:
        partial = Path(tmp) / exe.name
        done = subprocess.run([require_tool(cc), *WARNINGS, "-O2", "-o", str(partial), str(HARNESS)],
                              capture_output=True, text=True, check=False)
        if done.returncode != 0 or done.stderr.strip():
            raise compile_error(cc, done.stderr or done.stdout)
        os.replace(partial, exe)
    return exe


def windows_path(path: Path) -> str:
    """``path`` as Wine's default ``Z:`` drive (the Unix root) names it."""
    return "Z:" + str(Path(path).resolve()).replace("/", "\\")


def replay_under_wine(dll: Path, recordings: Sequence[np.ndarray], *, target: str, prefix: Path,
                      timeout: float = 300.0, cache_dir: Path | None = None) -> list[np.ndarray]:
    """Replay each recording (:data:`generator.oi_recording.TICK_DTYPE` rows) through ``dll`` in one
    Wine process (the DLL's static instance reset before each) and return the result rows of each.

    :param prefix: the ``WINEPREFIX`` folder (writable; created on first use).
    :raises WineError: Wine is not installed for ``target``, or the harness failed.
    """
    loader = wine_loader(target)
    if loader is None:
        raise WineError(f"no Wine for {target!r}: install wine64 (64-bit) and wine32:i386 (32-bit) "
                        "with scripts/bootstrap.sh", field="wine")
    exe = build_harness(target, cache_dir=cache_dir)
    env = {**os.environ, "WINEPREFIX": str(Path(prefix).resolve()), "WINEDEBUG": "-all",
           "WINEDLLOVERRIDES": "mscoree,mshtml="}  # no Mono/Gecko install dialogs in a fresh prefix
    env.pop("DISPLAY", None)
    with tempfile.TemporaryDirectory(prefix="hc-wine-") as tmp:
        args = [loader, str(exe), windows_path(dll)]
        outs = []
        for i, ticks in enumerate(recordings):
            inp, out = Path(tmp) / f"in{i}.bin", Path(tmp) / f"out{i}.bin"
            write_ticks(inp, ticks)
            args += [windows_path(inp), windows_path(out)]
            outs.append(out)
        try:
            done = subprocess.run(args, capture_output=True, text=True, env=env, timeout=timeout, check=False)
        except subprocess.TimeoutExpired:
            raise WineError(f"{exe.name} under {loader} did not finish in {timeout:.0f} s",
                            field="wine") from None
        if done.returncode != 0:
            raise WineError(f"{exe.name} under {loader} exited {done.returncode}: "
                            f"{done.stderr.strip()[-2000:]}", field="wine")
        return [read_results(out) for out in outs]
