"""Real compiles of the platform layer + test core: gcc, clang, mingw, caching, errors (SPEC §7)."""

from __future__ import annotations

import shutil
import subprocess
from pathlib import Path

import pytest

from generator import build as build_module
from generator.build import REQUIRED_EXPORTS, build, check_exports, exported_symbols, flags
from generator.c_layout import PLATFORM_DIR, assemble, render_io_header, render_io_source
from hillclimb.errors import BuildError

FIXTURE_CORE = Path(__file__).resolve().parent / "fixtures" / "c"
HEAP = {"malloc", "calloc", "realloc", "free", "aligned_alloc", "posix_memalign"}


@pytest.fixture
def src(tmp_path: Path) -> Path:
    return assemble(FIXTURE_CORE, tmp_path / "src")


@pytest.mark.parametrize("cc", ["gcc", "clang"])
def test_compiles_warning_free_and_exports_the_entry_points(src: Path, tmp_path: Path, cc: str) -> None:
    library = build(src, cc=cc, cache_dir=tmp_path / "cache")
    assert library.name == "libstatechart.so"
    exports = exported_symbols(library, target="linux")
    assert set(REQUIRED_EXPORTS) <= exports
    # -fvisibility=hidden: internal functions such as the parser's helpers stay private
    assert "be_u16" not in exports and "hc_inputs_from_sensors" not in exports


def test_no_heap_in_any_object(src: Path, tmp_path: Path) -> None:
    for source in sorted(src.glob("*.c")):
        obj = tmp_path / (source.stem + ".o")
        subprocess.run(["gcc", *flags("linux")[:-1], f"-I{src}", f"-I{src / 'lab'}", "-c", "-o", str(obj),
                        str(source)], check=True)
        undefined = subprocess.run(["nm", "-u", str(obj)], capture_output=True, text=True, check=True).stdout
        assert not HEAP & {line.split()[-1] for line in undefined.splitlines() if line.strip()}, source.name


def test_windows_dll_exports_the_cdecl_entry_points(src: Path, tmp_path: Path) -> None:
    dll = build(src, target="windows", cache_dir=tmp_path / "cache")
    assert dll.name == "libstatechart.dll"
    assert dll.read_bytes()[:2] == b"MZ"
    exports = exported_symbols(dll, target="windows")
    assert {"irobotNavigationStatechartSimulation", "hc_step_batch"} <= exports
    with pytest.raises(BuildError, match="not exported: nope"):
        check_exports(dll, target="windows", required=("nope",))


def test_cache_hit_skips_the_compiler_and_content_changes_miss(src: Path, tmp_path: Path,
                                                             monkeypatch: pytest.MonkeyPatch) -> None:
    cache = tmp_path / "cache"
    first = build(src, cache_dir=cache)
    again = assemble(FIXTURE_CORE, tmp_path / "elsewhere")  # same content, other folder
    calls: list[list[str]] = []
    real_run = subprocess.run

    def spy(args, **kwargs):  # type: ignore[no-untyped-def]
        calls.append(list(args))
        return real_run(args, **kwargs)

    monkeypatch.setattr(build_module.subprocess, "run", spy)
    assert build(again, cache_dir=cache) == first
    assert not any("-shared" in c for c in calls)
    (again / "hc_core.c").write_text((again / "hc_core.c").read_text() + "\n/* changed */\n")
    assert build(again, cache_dir=cache) != first
    assert build(src, cache_dir=cache, sanitize=False) == first


def test_compile_error_names_file_and_line(src: Path, tmp_path: Path) -> None:
    (src / "extra.c").write_text("int hc_extra(void);\nint hc_extra(void)\n{\n"
                                 "    int unused;\n    return 0;\n}\n")
    with pytest.raises(BuildError) as info:
        build(src, cache_dir=tmp_path / "cache")
    assert info.value.location.line == 4 and str(info.value.location.file).endswith("extra.c")
    assert "unused" in info.value.message


def test_missing_compiler_names_the_apt_package(src: Path, tmp_path: Path,
                                                monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(build_module.shutil, "which", lambda name: None)
    build_module.compiler_version.cache_clear()
    with pytest.raises(BuildError, match="apt-get install clang"):
        build(src, cc="clang", cache_dir=tmp_path / "cache")
    with pytest.raises(BuildError, match="apt-get install gcc-mingw-w64"):
        build(src, target="windows", cache_dir=tmp_path / "cache")
    build_module.compiler_version.cache_clear()


def test_bad_target_and_compiler_are_errors(src: Path) -> None:
    with pytest.raises(BuildError, match="unknown target"):
        build(src, target="mac")
    with pytest.raises(BuildError, match="mingw"):
        build(src, target="windows", cc="clang")
    with pytest.raises(BuildError, match="linux target"):
        build(src, target="windows", sanitize=True)


def test_makefile_builds_without_python(src: Path, tmp_path: Path) -> None:
    build(src, cache_dir=tmp_path / "cache")
    done = subprocess.run(["make", "-C", str(src), "linux"], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    assert {"irobotNavigationStatechartSimulation", "hc_step_batch"} <= exported_symbols(
        src / "libstatechart.so", target="linux")
    subprocess.run(["make", "-C", str(src), "clean"], check=True, capture_output=True)
    assert not (src / "libstatechart.so").exists()


def test_builds_against_the_labs_own_headers(src: Path, tmp_path: Path) -> None:
    lab = tmp_path / "lab-include"
    shutil.copytree(src / "lab", lab)
    shutil.rmtree(src / "lab")  # prove the project's copies are not used
    header = lab / "irobotSensorTypes.h"
    header.write_text(header.read_text().replace("#define IROBOT_SENSOR_TYPES_H",
                                                 "#define IROBOT_SENSOR_TYPES_H\n#define LAB_MARKER 1"))
    (src / "lab_probe.c").write_text('#include "irobotSensorTypes.h"\n'
                                     "typedef char lab_probe_check[LAB_MARKER];\n")
    assert build(src, lab_include=lab, cache_dir=tmp_path / "cache").is_file()


def test_checked_in_generated_files_match_interface() -> None:
    # hc_io.* are rendered from sim/interface.py; the copies in generator/c/ are for Makefile users
    assert (PLATFORM_DIR / "hc_io.h").read_text() == render_io_header()
    assert (PLATFORM_DIR / "hc_io.c").read_text() == render_io_source()


def test_core_without_header_is_rejected(tmp_path: Path) -> None:
    (tmp_path / "core").mkdir()
    with pytest.raises(BuildError, match="hc_core.h"):
        assemble(tmp_path / "core", tmp_path / "out")
    core = tmp_path / "clash"
    shutil.copytree(FIXTURE_CORE, core)
    (core / "hc_batch.c").write_text("/* clash */\n")
    with pytest.raises(BuildError, match="clashes"):
        assemble(core, tmp_path / "out2")
