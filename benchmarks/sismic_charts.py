"""sismic's own example and test charts through the generator: the README table (issue 10).

For every chart of ``tests/fixtures/sismic`` (copied from sismic's repository, see its NOTICE.md):
does ``generate`` succeed (else its one-line reason), does the C compile with
``-std=c99 -Wall -Wextra -Werror -pedantic`` under gcc and under clang, and does
``hillclimb equivalence --chart X --random N`` agree (N scenarios, seed 1). Prints a Markdown table.

Run: ``.venv/bin/python benchmarks/sismic_charts.py [--random 200] [--seed 1]``.
"""

from __future__ import annotations

import argparse
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(REPO))

from generator.build import build  # noqa: E402
from generator.differential import compile_chart, run_random  # noqa: E402
from generator.generate import generate  # noqa: E402
from hillclimb.errors import HillclimbError  # noqa: E402
from statecharts.loader import load_chart  # noqa: E402

FIXTURES = REPO / "tests" / "fixtures" / "sismic"


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--random", type=int, default=200, help="scenarios per chart")
    parser.add_argument("--seed", type=int, default=1)
    args = parser.parse_args()
    print(f"| chart | generates | gcc | clang | equivalence --random {args.random} | refusal |")
    print("| --- | --- | --- | --- | --- | --- |")
    passing = 0
    for path in sorted(FIXTURES.glob("*.yaml")):
        row = [path.stem]
        try:
            model = load_chart(path)
            with tempfile.TemporaryDirectory() as tmp:
                generate(model, tmp)
                row.append("yes")
                for cc in ("gcc", "clang"):
                    try:
                        build(Path(tmp), cc=cc)
                        row.append("yes")
                    except HillclimbError as exc:
                        row.append(f"no: {exc.describe().splitlines()[0]}")
            start = time.perf_counter()
            report = run_random(model, compile_chart(model), n=args.random, seed=args.seed)
            counts = ", ".join(f"{v} {k}" for k, v in sorted(report.verdicts.items()))
            verdict = "agree" if report.agrees else f"DIVERGED: {report.first.detail}"  # type: ignore[union-attr]
            row.append(f"{verdict} ({report.steps} steps: {counts}; {time.perf_counter() - start:.1f} s)")
            row.append("")
            passing += report.agrees and row[2] == row[3] == "yes"
        except HillclimbError as exc:
            line = getattr(exc.location, "line", None)
            reason = (f"line {line}: " if line else "") + exc.message
            row += ["no", "—", "—", "—", reason.replace("|", "\\|")]
        print("| " + " | ".join(row) + " |", flush=True)
    print(f"\n{passing} of {len(list(FIXTURES.glob('*.yaml')))} charts generate, compile under gcc and clang "
          "and agree with sismic")
    return 0


if __name__ == "__main__":
    sys.exit(main())
