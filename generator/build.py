"""Compile a controller directory (platform layer + core, see :func:`generator.c_layout.assemble`) into
``libstatechart.so`` or the CyberSim ``libstatechart.dll`` (64-bit, or 32-bit for the 32-bit LabVIEW
installations many labs run), with the warning flags of SPEC §7.

Builds are cached by a hash of the sources, the flags and the compiler's version, so rebuilding an
unchanged controller costs a file lookup. Every build also (re)writes a ``Makefile`` in the directory so
a user can build without Python (``make linux``, ``make windows``, ``make clean``).
"""

from __future__ import annotations

import functools
import hashlib
import os
import re
import shutil
import subprocess
import tempfile
from pathlib import Path

from hillclimb.errors import BuildError

#: SPEC §7: the generated C compiles warning-free with these on gcc and clang
WARNINGS = ("-std=c99", "-Wall", "-Wextra", "-Werror", "-pedantic")
OPTIMIZE = ("-O2",)
#: the simulator's library (linux) is optimized across its files: the stream entry then inlines the
#: frame parser and the sensor-struct conversion (passed by value), ~30 ns of a one-robot tick's ~120 ns
#: in C; the same IEEE arithmetic (no fast-math, no FMA without -march), so the same results
LINUX_LTO = ("-flto",)
SANITIZE = ("-fsanitize=address,undefined", "-fno-sanitize-recover=all", "-fno-omit-frame-pointer", "-g")
LINUX_SHARED = ("-fPIC", "-fvisibility=hidden", "-DHC_BUILD_DLL", "-shared")
WINDOWS_SHARED = ("-DHC_BUILD_DLL", "-shared", "-static-libgcc")
#: i686 does double arithmetic on the x87 stack (80-bit intermediates) unless told otherwise; SSE2
#: gives the IEEE double rounding of x86-64, so the 32-bit DLL computes what the 64-bit one does
WINDOWS32_FLOAT = ("-msse2", "-mfpmath=sse")
MINGW_CC = "x86_64-w64-mingw32-gcc"
MINGW_OBJDUMP = "x86_64-w64-mingw32-objdump"
MINGW32_CC = "i686-w64-mingw32-gcc"
MINGW32_OBJDUMP = "i686-w64-mingw32-objdump"
#: the 32-bit DLL keeps the name CyberSim/LabVIEW load; ``hillclimb build`` copies it as libstatechart32.dll
LIBRARY_NAMES = {"linux": "libstatechart.so", "windows": "libstatechart.dll",
                 "windows32": "libstatechart.dll"}
#: name of the copy ``hillclimb build`` puts into the controller folder (both DLLs can sit side by side)
FOLDER_NAMES = {**LIBRARY_NAMES, "windows32": "libstatechart32.dll"}
#: the mingw compiler and objdump of each Windows target
MINGW = {"windows": (MINGW_CC, MINGW_OBJDUMP), "windows32": (MINGW32_CC, MINGW32_OBJDUMP)}
#: Debian packages that provide each tool (named in the error when one is missing)
APT_PACKAGES = {"gcc": "gcc", "clang": "clang", MINGW_CC: "gcc-mingw-w64-x86-64",
                MINGW_OBJDUMP: "binutils-mingw-w64-x86-64", MINGW32_CC: "gcc-mingw-w64-i686",
                MINGW32_OBJDUMP: "binutils-mingw-w64-i686", "nm": "binutils"}
#: the CyberSim entry and the simulator's batch entry, plus what CController needs
REQUIRED_EXPORTS = ("irobotNavigationStatechartSimulation", "hc_step_batch", "hc_simulation_step",
                    "hc_stream_step_batch", "hc_init_batch", "hc_controller_size", "hc_controller_alignment",
                    "hc_state_name", "hc_state_count", "hc_transition_name", "hc_transition_count",
                    "hc_decode_stream", "hc_static_reset")


def cache_root() -> Path:
    """``$HILLCLIMB_CACHE``, else ``~/.cache/hillclimb``, else ``.hillclimb-cache/`` in the working dir."""
    if os.environ.get("HILLCLIMB_CACHE"):
        return Path(os.environ["HILLCLIMB_CACHE"])
    home = Path.home() / ".cache" / "hillclimb"
    try:
        home.mkdir(parents=True, exist_ok=True)
        if os.access(home, os.W_OK):
            return home
    except OSError:
        pass
    return Path.cwd() / ".hillclimb-cache"


def require_tool(name: str) -> str:
    path = shutil.which(name)
    if path is None:
        package = APT_PACKAGES.get(name, name)
        raise BuildError(f"compiler/tool {name!r} not found on PATH; install it with "
                         f"'apt-get install {package}'", field="cc")
    return path


@functools.cache
def compiler_version(cc: str) -> str:
    """First line of ``cc --version`` (part of the cache key)."""
    out = subprocess.run([require_tool(cc), "--version"], capture_output=True, text=True, check=False)
    return out.stdout.splitlines()[0] if out.stdout else cc


def _compiler(target: str, cc: str) -> str:
    if target == "linux":
        if cc not in ("gcc", "clang") and not Path(cc).name.startswith(("gcc", "clang", "cc")):
            raise BuildError(f"unknown compiler {cc!r}; expected 'gcc' or 'clang'", field="cc")
        return cc
    if target in MINGW:
        mingw = MINGW[target][0]
        if cc not in ("gcc", mingw):
            raise BuildError(f"the Windows DLL is built with {mingw} (cc='gcc'), not {cc!r}", field="cc")
        return mingw
    raise BuildError(f"unknown target {target!r}; expected 'linux', 'windows' or 'windows32'", field="target")


def flags(target: str, *, sanitize: bool = False) -> list[str]:
    """Compile-and-link flags (without include paths and sources)."""
    if target in MINGW:
        if sanitize:
            raise BuildError("sanitizers are only supported for the linux target", field="sanitize")
        return [*WARNINGS, *OPTIMIZE, *WINDOWS_SHARED, *(WINDOWS32_FLOAT if target == "windows32" else ())]
    return [*WARNINGS, *(("-O1",) if sanitize else (*OPTIMIZE, *LINUX_LTO)), *LINUX_SHARED,
            *(SANITIZE if sanitize else ())]


def _inputs(src_dir: Path, lab_include: Path) -> tuple[list[Path], list[Path]]:
    sources = sorted(src_dir.glob("*.c"))
    if not sources:
        raise BuildError("no .c sources to compile", file=src_dir)
    headers = sorted(src_dir.glob("*.h")) + sorted(lab_include.glob("*.h"))
    return sources, headers


def _cache_key(files: list[Path], command: list[str], version: str) -> str:
    digest = hashlib.sha256()
    for path in files:
        digest.update(path.name.encode() + b"\0" + path.read_bytes() + b"\0")
    digest.update("\0".join(command).encode() + b"\0" + version.encode())
    return digest.hexdigest()[:24]


def compile_error(cc: str, stderr: str) -> BuildError:
    match = re.search(r"^([^\s:][^:\n]*\.[ch]):(\d+):", stderr, re.MULTILINE)
    message = f"{cc} failed:\n{stderr.strip()}"
    if match:
        return BuildError(message, file=match.group(1), line=int(match.group(2)))
    return BuildError(message)


def build(src_dir: Path, *, target: str = "linux", cc: str = "gcc", sanitize: bool = False,
          lab_include: Path | None = None, cache_dir: Path | None = None) -> Path:
    """Compile every ``.c`` file of ``src_dir`` into a shared library and return its (cached) path.

    :param target: ``"linux"`` (``libstatechart.so``), ``"windows"`` (64-bit ``libstatechart.dll`` by
        mingw) or ``"windows32"`` (32-bit, i686 mingw); a DLL's export table is checked for
        :data:`REQUIRED_EXPORTS` under their undecorated names.
    :param cc: ``"gcc"`` or ``"clang"`` (linux); the Windows build always uses mingw gcc.
    :param sanitize: add AddressSanitizer and UBSan (linux only; load with the sanitizer runtime preloaded).
    :param lab_include: build against the lab's own ``irobot*.h`` in this folder instead of ``src_dir/lab``.
    :raises BuildError: a missing compiler (naming the apt package), or the compiler's error message.
    """
    src_dir = Path(src_dir).resolve()
    lab = Path(lab_include).resolve() if lab_include is not None else src_dir / "lab"
    compiler = _compiler(target, cc)
    write_makefile(src_dir)
    sources, headers = _inputs(src_dir, lab)
    command = [*flags(target, sanitize=sanitize), f"-I{src_dir}", f"-I{lab}"]
    # the key holds file names and contents, not paths: the same controller assembled twice is one build
    key = _cache_key(sources + headers, [compiler, target, *command[:-2]], compiler_version(compiler))
    out_dir = (Path(cache_dir) if cache_dir is not None else cache_root()) / key
    library = out_dir / LIBRARY_NAMES[target]
    if library.is_file():
        return library
    out_dir.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory(dir=out_dir) as tmp:
        partial = Path(tmp) / library.name
        args = [require_tool(compiler), *command, "-o", str(partial), *map(str, sources)]
        if target == "linux":
            args.append("-lm")
        done = subprocess.run(args, capture_output=True, text=True, check=False)
        if done.returncode != 0 or done.stderr.strip():
            raise compile_error(compiler, done.stderr or done.stdout)
        check_exports(partial, target=target)
        os.replace(partial, library)  # atomic: parallel builds of one key never see half a file
    return library


def exported_symbols(library: Path, *, target: str) -> set[str]:
    """Names in the export table of a DLL (``objdump -p``) or the dynamic symbols of a ``.so``."""
    if target in MINGW:
        dump = subprocess.run([require_tool(MINGW[target][1]), "-p", str(library)], capture_output=True,
                              text=True, check=False).stdout
        table = dump.split("[Ordinal/Name Pointer] Table", 1)
        if len(table) < 2:
            return set()
        return set(re.findall(r"^\s*\[\s*\d+\]\s+(\S+)\s*$", table[1], re.MULTILINE))
    dump = subprocess.run([require_tool("nm"), "-D", "--defined-only", str(library)], capture_output=True,
                          text=True, check=False).stdout
    return {parts[-1] for parts in (line.split() for line in dump.splitlines()) if len(parts) >= 3
            and parts[1] == "T"}


def check_exports(library: Path, *, target: str, required: tuple[str, ...] = REQUIRED_EXPORTS) -> None:
    """:raises BuildError: an entry point is missing from the library's export table."""
    missing = sorted(set(required) - exported_symbols(library, target=target))
    if missing:
        raise BuildError(f"not exported: {', '.join(missing)} (HC_API/HC_BUILD_DLL missing?)", file=library)


def render_makefile() -> str:
    """A Makefile with the same flags as :func:`build` (targets ``linux``, ``windows``, ``windows32``,
    ``clean``)."""
    def join(items: tuple[str, ...]) -> str:
        return " ".join(items)

    dll32 = FOLDER_NAMES["windows32"]
    return f"""# Generated by generator/build.py: build the controller without Python.
# make linux | make windows | make windows32 | make clean
# (LAB_INCLUDE=/path/to/lab/headers to use the lab's own)
CC = gcc
MINGW_CC = {MINGW_CC}
MINGW32_CC = {MINGW32_CC}
LAB_INCLUDE = lab
CFLAGS = {join(WARNINGS)} {join(OPTIMIZE)}
SOURCES = $(wildcard *.c)
HEADERS = $(wildcard *.h) $(wildcard $(LAB_INCLUDE)/*.h)

linux: {LIBRARY_NAMES["linux"]}
windows: {LIBRARY_NAMES["windows"]}
windows32: {dll32}

{LIBRARY_NAMES["linux"]}: $(SOURCES) $(HEADERS)
\t$(CC) $(CFLAGS) {join(LINUX_LTO)} {join(LINUX_SHARED)} -I. -I$(LAB_INCLUDE) -o $@ $(SOURCES) -lm

{LIBRARY_NAMES["windows"]}: $(SOURCES) $(HEADERS)
\t$(MINGW_CC) $(CFLAGS) {join(WINDOWS_SHARED)} -I. -I$(LAB_INCLUDE) -o $@ $(SOURCES)

{dll32}: $(SOURCES) $(HEADERS)
\t$(MINGW32_CC) $(CFLAGS) {join(WINDOWS_SHARED)} {join(WINDOWS32_FLOAT)} -I. -I$(LAB_INCLUDE) -o $@ $(SOURCES)

clean:
\trm -f {LIBRARY_NAMES["linux"]} {LIBRARY_NAMES["windows"]} {dll32}

.PHONY: linux windows windows32 clean
"""


def write_makefile(src_dir: Path) -> Path:
    """Write :func:`render_makefile` to ``src_dir/Makefile`` (only when it changed)."""
    path = Path(src_dir) / "Makefile"
    text = render_makefile()
    if not path.is_file() or path.read_text() != text:
        path.write_text(text)
    return path
