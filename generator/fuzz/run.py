"""Build the libFuzzer harness against a controller core and run it for a bounded time.

``python -m generator.fuzz.run [CORE_DIR] [--seconds 20]`` (default core: the test fixture), or
``python -m generator.fuzz.run --chart statecharts/charts/controller.yaml`` to fuzz the *generated*
controller of a chart through its CyberSim DLL entry ``irobotNavigationStatechartSimulation`` and the
OI stream parser behind it (issue 12 item 9). The harness is compiled by clang with
``-fsanitize=fuzzer,address,undefined`` (SPEC §7: the stream parser never crashes and never reads out of
bounds); exit status 0 means no finding. The kept corpus (``generator/fuzz/corpus/``: well-formed
frames with odometry and accelerometer, see :func:`write_seed_corpus`) seeds every run read-only; the
inputs a run discovers go to a scratch folder.
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import tempfile
from pathlib import Path

from generator.build import WARNINGS, compile_error, require_tool
from generator.c_layout import assemble
from hillclimb.errors import HillclimbError

HARNESS = Path(__file__).resolve().parent / "fuzz_stream.c"
#: the kept seed corpus (read-only during runs)
CORPUS = Path(__file__).resolve().parent / "corpus"
FIXTURE_CORE = Path(__file__).resolve().parents[2] / "tests" / "fixtures" / "c"
FUZZ_FLAGS = ("-fsanitize=fuzzer,address,undefined", "-fno-sanitize-recover=all", "-g", "-O1")


def build_fuzzer(core_dir: Path, work_dir: Path) -> Path:
    """Assemble ``core_dir`` with the platform layer in ``work_dir`` and link the harness; returns the binary.

    :raises BuildError: clang is missing or the compile failed.
    """
    # a generated controller folder already holds the platform layer (generate() assembles it)
    src = core_dir if (core_dir / "hc_platform.h").is_file() else assemble(core_dir, work_dir / "src")
    binary = work_dir / "fuzz_stream"
    args = [require_tool("clang"), *WARNINGS, *FUZZ_FLAGS, f"-I{src}", f"-I{src / 'lab'}", "-o", str(binary),
            str(HARNESS), *map(str, sorted(src.glob("*.c"))), "-lm"]
    done = subprocess.run(args, capture_output=True, text=True, check=False)
    if done.returncode != 0:
        raise compile_error("clang", done.stderr)
    return binary


def generated_core(chart: Path, work_dir: Path) -> Path:
    """Generate the C controller of ``chart`` into ``work_dir / "core"`` (what the harness links)."""
    from generator.generate import generate

    out = work_dir / "core"
    generate(chart, out)
    return out


def run_fuzzer(binary: Path, *, seconds: int, corpus: Path, seed: int = 1,
               seeds: tuple[Path, ...] = ()) -> subprocess.CompletedProcess[str]:
    """Run the harness for ``seconds`` (libFuzzer ``-max_total_time``), seeded, with ``corpus`` as its
    working corpus and ``seeds`` as further corpus folders it only reads; a returncode of 0 means no
    crash, sanitizer report or failed check."""
    corpus.mkdir(parents=True, exist_ok=True)
    args = [str(binary), f"-max_total_time={seconds}", f"-seed={seed}", "-max_len=128",
            "-print_final_stats=1", str(corpus), *(str(s) for s in seeds if s.is_dir())]
    return subprocess.run(args, capture_output=True, text=True, check=False, cwd=corpus.parent)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("core", nargs="?", type=Path, default=FIXTURE_CORE, help="controller core folder")
    parser.add_argument("--chart", type=Path, default=None,
                        help="fuzz the controller generated from this chart instead of CORE")
    parser.add_argument("--seconds", type=int, default=20, help="fuzzing time budget")
    args = parser.parse_args(argv)
    with tempfile.TemporaryDirectory(prefix="hc-fuzz-") as tmp:
        try:
            core = generated_core(args.chart, Path(tmp)) if args.chart is not None else args.core
            binary = build_fuzzer(core, Path(tmp))
        except HillclimbError as exc:
            print(f"error: {exc.describe()}", file=sys.stderr)
            return 2
        done = run_fuzzer(binary, seconds=args.seconds, corpus=Path(tmp) / "corpus", seeds=(CORPUS,))
        sys.stdout.write(done.stderr[-3000:])
        print("fuzz: no findings" if done.returncode == 0 else f"fuzz: FINDING (exit {done.returncode})")
        return done.returncode


def write_seed_corpus(folder: Path = CORPUS) -> list[Path]:
    """(Re)write the kept corpus: harness inputs of the form frame data bytes (a group-6 frame without
    header, count, packet id and checksum) + netDistance/netAngle (int32) + accelerometer (3 doubles),
    for a resting robot, play pressed, each bumper, a wall, every cliff and a tilt of 0.02 g²."""
    import struct

    from generator.oi_stream import encode_group6
    from sim.interface import empty_inputs

    cases: dict[str, dict[str, float]] = {
        "rest": {}, "play": {"play": 1}, "bump-left": {"bumpLeft": 1, "play": 1},
        "bump-right": {"bumpRight": 1}, "wall": {"wall": 1, "wallSignal": 900},
        "cliffs": {"cliffLeft": 1, "cliffFrontLeft": 1, "cliffFrontRight": 1, "cliffRight": 1},
        "drops": {"wheeldropLeft": 1, "wheeldropRight": 1, "wheeldropCaster": 1},
    }
    folder.mkdir(parents=True, exist_ok=True)
    written = []
    for k, (name, fields) in enumerate(cases.items()):
        rec = empty_inputs(1)
        for field, value in fields.items():
            rec[field] = value
        frame = encode_group6(rec[0])
        accel = (0.15, 0.05, 0.99) if k % 2 else (0.0, 0.0, 1.0)
        blob = frame[3:-1] + struct.pack("<ii", 25 * k, 20 * k - 60) + struct.pack("<3d", *accel)
        path = folder / f"{name}.bin"
        path.write_bytes(blob)
        written.append(path)
    return written


if __name__ == "__main__":
    raise SystemExit(main())
