"""The Windows DLLs exercised, not only built: ``oi_replay.exe`` (mingw) loads ``libstatechart.dll`` with
LoadLibrary/GetProcAddress under Wine and replays the CyberSim calls of whole NHC1 and NHC3 missions of
the thesis controller, plus malformed calls; the return codes and wheel speeds equal the Linux ``.so``'s
byte for byte, for the 64-bit and the 32-bit DLL (issue 10).

One Wine prefix and one Wine process per DLL serve the whole module (Wine's start-up is the slow part).
The Wine tests skip only where Wine is not installed (``scripts/bootstrap.sh`` installs it)."""

from __future__ import annotations

import subprocess
from pathlib import Path

import numpy as np
import pytest

from generator.build import MINGW, REQUIRED_EXPORTS, build, exported_symbols, require_tool
from generator.controller import from_chart, load_library
from generator.generate import generate
from generator.oi_recording import (
    MAGIC_IN,
    MALFORMED_CODES,
    RESULT_DTYPE,
    TICK_DTYPE,
    UNTOUCHED_LEFT,
    UNTOUCHED_RIGHT,
    malformed_calls,
    read_ticks,
    record_mission,
    replay_library,
    write_ticks,
)
from generator.wine import WineError, replay_under_wine, wine_loader
from hillclimb.errors import HillclimbError
from runtime.sismic_controller import DEFAULT_CHART
from sim.world.builtin import load_world

#: (world, seed) of the recorded missions: the thesis's two Navigation and Hill Climb environments
MISSIONS = (("nhc1", 1), ("nhc3", 1))
#: mission cap: on today's model both missions end by themselves before it (~48 000 and ~51 500 ticks);
#: the cap bounds the test's time whatever the simulator does (60 000 ticks at 15 ms)
MAX_TIME = 900.0


@pytest.fixture(scope="module")
def cache(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return tmp_path_factory.mktemp("wine-cache")


@pytest.fixture(scope="module")
def libraries(tmp_path_factory: pytest.TempPathFactory, cache: Path) -> dict[str, Path]:
    """The thesis controller as ``.so``, 64-bit DLL and 32-bit DLL (one generated source folder)."""
    src = tmp_path_factory.mktemp("thesis-c")
    generate(DEFAULT_CHART, src)
    return {target: build(src, target=target, cache_dir=cache)
            for target in ("linux", "windows", "windows32")}


@pytest.fixture(scope="module")
def recordings(libraries: dict[str, Path]) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """Per mission, the recorded calls and the wheel commands the C controller gave in that mission."""
    out = {}
    for world, seed in MISSIONS:
        ctl = from_chart(None, n=1, via_stream=True)
        ticks, commands, result = record_mission(load_world(world), ctl, seed=seed, faults="thesis",
                                                 max_time=MAX_TIME)
        # every call of the mission was recorded: the controller is also called on the tick at which
        # the referee ends a mission; at the time cap the simulation stops without that last call
        last_call = 0 if result.outcome == "timeout" else 1
        assert result.outcome != "error" and len(ticks) == result.ticks + last_call, (world, result)
        out[world] = (ticks, commands)
    # malformed calls spliced into NHC1 while the robot drives: the good call after each bad one
    # continues the mission, so the return codes and the state after a refusal are both compared
    ticks = out["nhc1"][0]
    at = int(np.flatnonzero(out["nhc1"][1]["right"] != 0)[100])
    out["malformed"] = (np.concatenate([ticks[:at], malformed_calls(ticks[at]), ticks[at:at + 2000]]),
                        np.zeros(0, dtype=RESULT_DTYPE))
    return out


@pytest.fixture(scope="module")
def linux_results(libraries: dict[str, Path],
                  recordings: dict[str, tuple[np.ndarray, np.ndarray]]) -> dict[str, np.ndarray]:
    lib = load_library(libraries["linux"])
    return {name: replay_library(lib, ticks) for name, (ticks, _) in recordings.items()}


@pytest.fixture(scope="module")
def wine_prefix(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return tmp_path_factory.mktemp("wineprefix")


def _under_wine(target: str, libraries: dict[str, Path], recordings: dict[str, tuple[np.ndarray, np.ndarray]],
                prefix: Path, cache: Path) -> dict[str, np.ndarray]:
    if wine_loader(target) is None:
        what = "wine64" if target == "windows" else "wine32:i386 (i386 multiarch)"
        pytest.skip(f"{what} is not installed (scripts/bootstrap.sh installs it)")
    names = list(recordings)
    results = replay_under_wine(libraries[target], [recordings[n][0] for n in names], target=target,
                                prefix=prefix, cache_dir=cache)
    return dict(zip(names, results, strict=True))


@pytest.fixture(scope="module")
def wine64_results(libraries: dict[str, Path], recordings: dict[str, tuple[np.ndarray, np.ndarray]],
                   wine_prefix: Path, cache: Path) -> dict[str, np.ndarray]:
    return _under_wine("windows", libraries, recordings, wine_prefix, cache)


@pytest.fixture(scope="module")
def wine32_results(libraries: dict[str, Path], recordings: dict[str, tuple[np.ndarray, np.ndarray]],
                   wine_prefix: Path, cache: Path) -> dict[str, np.ndarray]:
    return _under_wine("windows32", libraries, recordings, wine_prefix, cache)


def test_the_recorded_calls_replay_the_mission_on_the_so(
        recordings: dict[str, tuple[np.ndarray, np.ndarray]], linux_results: dict[str, np.ndarray]) -> None:
    for world, _seed in MISSIONS:
        ticks, commands = recordings[world]
        got = linux_results[world]
        # the static-instance entry, fed the recorded frames, drives exactly as the mission's controller
        assert got.tobytes() == commands.tobytes(), world
        assert (got["code"] == 0).all() and len(ticks) > 10_000
        assert (got["right"] != got["left"]).any() and (got["right"] > 0).any()  # turns and drives


def test_malformed_calls_return_the_parser_codes_and_the_controller_carries_on(
        recordings: dict[str, tuple[np.ndarray, np.ndarray]], linux_results: dict[str, np.ndarray]) -> None:
    got, clean = linux_results["malformed"], linux_results["nhc1"]
    at = int(np.flatnonzero(recordings["nhc1"][1]["right"] != 0)[100])
    assert got[:at].tobytes() == clean[:at].tobytes()
    spliced = got[at:at + 2 * len(MALFORMED_CODES)]
    bad, good = spliced[0::2], spliced[1::2]
    assert tuple(bad["code"]) == MALFORMED_CODES
    # a parsed-but-bad frame stops the robot; a bad argument leaves the outputs untouched
    stops = bad["code"] >= 2
    assert (bad["right"][stops] == 0).all() and (bad["left"][stops] == 0).all()
    untouched = (bad["right"] == UNTOUCHED_RIGHT) | (bad["left"] == UNTOUCHED_LEFT)
    assert untouched[~stops].all()
    assert (good["code"] == 0).all() and (good["right"] != 0).any()


@pytest.mark.parametrize("target", ["windows", "windows32"])
def test_dll_exports_the_undecorated_cdecl_names(libraries: dict[str, Path], target: str) -> None:
    dll = libraries[target]
    exports = exported_symbols(dll, target=target)
    assert set(REQUIRED_EXPORTS) <= exports
    # __cdecl: no stdcall decoration (name@32) and no leading underscore in the export table, so
    # LabVIEW's Call Library Function Node finds "irobotNavigationStatechartSimulation" with "C" calling
    assert not any("@" in name or name.startswith("_") for name in exports)
    header = subprocess.run([require_tool(MINGW[target][1]), "-f", str(dll)], capture_output=True, text=True,
                            check=True).stdout
    assert ("pei-x86-64" if target == "windows" else "pei-i386") in header


def test_64bit_dll_under_wine_equals_the_so_byte_for_byte(linux_results: dict[str, np.ndarray],
                                                          wine64_results: dict[str, np.ndarray]) -> None:
    for name, expected in linux_results.items():
        assert wine64_results[name].tobytes() == expected.tobytes(), name


def test_32bit_dll_under_wine_equals_the_so_byte_for_byte(linux_results: dict[str, np.ndarray],
                                                          wine32_results: dict[str, np.ndarray]) -> None:
    for name, expected in linux_results.items():
        assert wine32_results[name].tobytes() == expected.tobytes(), name


def test_harness_failures_are_one_clear_error(tmp_path: Path, libraries: dict[str, Path],
                                              wine64_results: dict[str, np.ndarray], wine_prefix: Path,
                                              cache: Path) -> None:
    ticks = np.zeros(1, dtype=TICK_DTYPE)
    with pytest.raises(WineError, match=r"exited 3: oi_replay: LoadLibrary\(.*nothing.dll\) failed"):
        replay_under_wine(tmp_path / "nothing.dll", [ticks], target="windows", prefix=wine_prefix,
                          cache_dir=cache)


def test_recording_files_round_trip_and_bad_files_are_refused(tmp_path: Path) -> None:
    calls = malformed_calls(np.zeros((), dtype=TICK_DTYPE))
    path = write_ticks(tmp_path / "calls.bin", calls)
    assert path.read_bytes()[:8] == MAGIC_IN and len(path.read_bytes()) == 8 + 104 * len(calls)
    assert read_ticks(path).tobytes() == calls.tobytes()
    path.write_bytes(path.read_bytes()[:-1])
    with pytest.raises(HillclimbError, match="not a whole number of 104-byte records"):
        read_ticks(path)
    path.write_bytes(b"garbage")
    with pytest.raises(HillclimbError, match="expected magic HCOIREC1"):
        read_ticks(path)
