"""Build the libFuzzer harness against a controller core and run it for a bounded time.

``python -m generator.fuzz.run [CORE_DIR] [--seconds 20]`` (default core: the test fixture). The
harness is compiled by clang with ``-fsanitize=fuzzer,address,undefined`` (SPEC §7: the stream parser
never crashes and never reads out of bounds); exit status 0 means no finding.
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import tempfile
from pathlib import Path

from generator.build import WARNINGS, compile_error, require_tool
from generator.c_layout import assemble

HARNESS = Path(__file__).resolve().parent / "fuzz_stream.c"
FIXTURE_CORE = Path(__file__).resolve().parents[2] / "tests" / "fixtures" / "c"
FUZZ_FLAGS = ("-fsanitize=fuzzer,address,undefined", "-fno-sanitize-recover=all", "-g", "-O1")


def build_fuzzer(core_dir: Path, work_dir: Path) -> Path:
    """Assemble ``core_dir`` with the platform layer in ``work_dir`` and link the harness; returns the binary.

    :raises BuildError: clang is missing or the compile failed.
    """
    src = assemble(core_dir, work_dir / "src")
    binary = work_dir / "fuzz_stream"
    args = [require_tool("clang"), *WARNINGS, *FUZZ_FLAGS, f"-I{src}", f"-I{src / 'lab'}", "-o", str(binary),
            str(HARNESS), *map(str, sorted(src.glob("*.c"))), "-lm"]
    done = subprocess.run(args, capture_output=True, text=True, check=False)
    if done.returncode != 0:
        raise compile_error("clang", done.stderr)
    return binary


def run_fuzzer(binary: Path, *, seconds: int, corpus: Path,
               seed: int = 1) -> subprocess.CompletedProcess[str]:
    """Run the harness for ``seconds`` (libFuzzer ``-max_total_time``), seeded, with ``corpus`` as its
    working corpus; a returncode of 0 means no crash, sanitizer report or failed check."""
    corpus.mkdir(parents=True, exist_ok=True)
    args = [str(binary), f"-max_total_time={seconds}", f"-seed={seed}", "-max_len=128",
            "-print_final_stats=1", str(corpus)]
    return subprocess.run(args, capture_output=True, text=True, check=False, cwd=corpus.parent)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("core", nargs="?", type=Path, default=FIXTURE_CORE, help="controller core folder")
    parser.add_argument("--seconds", type=int, default=20, help="fuzzing time budget")
    args = parser.parse_args(argv)
    with tempfile.TemporaryDirectory(prefix="hc-fuzz-") as tmp:
        binary = build_fuzzer(args.core, Path(tmp))
        done = run_fuzzer(binary, seconds=args.seconds, corpus=Path(tmp) / "corpus")
        sys.stdout.write(done.stderr[-3000:])
        print("fuzz: no findings" if done.returncode == 0 else f"fuzz: FINDING (exit {done.returncode})")
        return done.returncode


if __name__ == "__main__":
    raise SystemExit(main())
