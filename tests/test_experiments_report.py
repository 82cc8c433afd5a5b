"""Report from a results database: tables beside the thesis's numbers, embedded plots."""

from __future__ import annotations

import json
import re
from html.parser import HTMLParser
from pathlib import Path

from hillclimb.experiments.report import write_report
from hillclimb.experiments.spec import load_spec
from hillclimb.experiments.store import ResultStore
from hillclimb.experiments.thesis_tables import thesis_result


def test_thesis_numbers_by_setting() -> None:
    assert thesis_result({"N_DIRECTIONS": 18, "CELL_SIZE": 350, "DRIVE_SPEED": 40}, "nhc1") == "655.8*"
    assert thesis_result({"N_DIRECTIONS": 24, "CELL_SIZE": 350, "DRIVE_SPEED": 40}, "nhc1") == "—"
    assert thesis_result({"N_DIRECTIONS": 18, "CELL_SIZE": 500, "DRIVE_SPEED": 40}, "nhc3") == "856.9"
    assert thesis_result({"N_DIRECTIONS": 18, "CELL_SIZE": 350, "DRIVE_SPEED": 80}, "nhc3") == "147.3"
    assert thesis_result({"N_DIRECTIONS": 24, "CELL_SIZE": 500, "DRIVE_SPEED": 40}, "nhc1") is None
    assert thesis_result({"N_DIRECTIONS": 18, "CELL_SIZE": 350, "DRIVE_SPEED": 40}, "other") is None


def test_report_tables_and_embedded_images(tmp_path: Path) -> None:
    spec = load_spec("thesis-4.3").with_overrides(seeds=4)
    rows = []
    for setting in spec.settings[:2]:  # 20 and 40 mm/s
        for world in ("nhc1", "nhc3"):
            for seed in range(4):
                ok = seed < (3 if setting.as_dict()["DRIVE_SPEED"] == 20 else 1)
                rows.append(
                    {
                        "spec_hash": spec.hash,
                        "spec_name": spec.name,
                        "setting_key": setting.key,
                        "setting_json": json.dumps(setting.as_dict()),
                        "world": world,
                        "seed": seed,
                        "outcome": "success" if ok else "timeout",
                        "search_time": 100.0 * (seed + 1) if ok else None,
                        "mission_time": 200.0 * (seed + 1) if ok else 7200.0,
                        "collisions": 0,
                        "distance": 1.0,
                        "ticks": 10,
                        "run_time": 0.01,
                        "controller": "sismic",
                    }
                )
    db = tmp_path / "r.db"
    with ResultStore(db) as store:
        store.add_spec(spec.hash, spec.name, spec.to_json())
        store.add_runs(rows)
    md, html = write_report(db, tmp_path / "report", trajectories=False)
    text = md.read_text()
    # 20 mm/s on nhc1: 3 of 4 succeed at 200, 400, 600 s (search 100, 200, 300 s) → KM medians 400 and
    # 200 s, quartiles [200 s, 600 s] and [100 s, 300 s]; the thesis's 1021 s beside the search median
    line = next(x for x in text.splitlines() if x.startswith("| DRIVE_SPEED=20 | nhc1 |"))
    assert "| 4 | 75% [30%, 95%] | success 3, timeout 1 | 200 s [100 s, 300 s] | 1 021 s |" in line
    assert "| 1 021 s | 400 s [200 s, 600 s] |" in line
    base = next(x for x in text.splitlines() if x.startswith("| DRIVE_SPEED=40 | nhc3 |"))
    # one success of four: the median and Q3 are never reached (censored at the 7 200 s cap)
    assert "| >7 200 s [100 s, >7 200 s] | 1 453 s\\* | >7 200 s [200 s, >7 200 s] |" in base
    assert base.endswith("| baseline |")
    assert (tmp_path / "report" / "s0-survival.png").is_file()
    page = html.read_text()
    assert page.count("data:image/png;base64,") == 3 and "<td>1 453 s*</td>" in page


TINY_SPEC = """\
name: tiny-4.3
description: "Thesis Table 4.3 reduced: two drive speeds, three seeds, NHC1"
controller: {kind: c}
base: {N_DIRECTIONS: 18, CELL_SIZE: 350}
grid: {DRIVE_SPEED: [40, 100]}
worlds: [nhc1]
seeds: 3
faults: clean
start_jitter: {position_sd: 0.02, heading_sd_deg: 2.0}
max_time: 1200
batch: 3
"""
#: a time or a censored bound: ``647 s``, ``1 021 s``, ``>1 200 s``
TIME = r">?\d{1,3}(?: \d{3})* s"


class Page(HTMLParser):
    """The parts of the report page the tests read: meta tags, tables (cell text), images, code."""

    def __init__(self) -> None:
        super().__init__()
        self.meta: dict[str, str] = {}
        self.tables: list[list[list[str]]] = []
        self.images: list[dict[str, str]] = []
        self.code: list[str] = []
        self.text: list[str] = []
        self._cell: list[str] | None = None
        self._in_code = False

    def handle_starttag(self, tag: str, attrs: list[tuple[str, str | None]]) -> None:
        a = {k: v or "" for k, v in attrs}
        if tag == "meta" and "name" in a:
            self.meta[a["name"]] = a.get("content", "")
        elif tag == "table":
            self.tables.append([])
        elif tag == "tr":
            self.tables[-1].append([])
        elif tag in ("td", "th"):
            self._cell = []
        elif tag == "img":
            self.images.append(a)
        elif tag == "code":
            self._in_code = True

    def handle_endtag(self, tag: str) -> None:
        if tag in ("td", "th") and self._cell is not None:
            self.tables[-1][-1].append("".join(self._cell).strip())
            self._cell = None
        elif tag == "code":
            self._in_code = False

    def handle_data(self, data: str) -> None:
        self.text.append(data)
        if self._cell is not None:
            self._cell.append(data)
        if self._in_code:
            self.code.append(data)


def test_html_report_of_a_tiny_real_sweep(tmp_path: Path) -> None:
    """A real sweep (generated C controller, NHC1, 40 and 100 mm/s, 3 seeds, 1 200 s cap) → report.html
    parsed as HTML: viewport meta tag, Markdown rendered (no backticks left, code elements instead),
    the thesis's number in the column beside the search median, times and censored bounds written
    ``647 s`` / ``>1 200 s``, and every image slot filled with an embedded PNG."""
    from hillclimb.experiments.executor import run_sweep

    spec_path = tmp_path / "tiny.yaml"
    spec_path.write_text(TINY_SPEC)
    spec = load_spec(spec_path)
    db = tmp_path / "r.db"
    run_sweep(spec, db=db, workers=1, progress=False)
    with ResultStore(db, readonly=True) as store:
        runs = list(store.runs())
    assert len(runs) == 6
    md, html = write_report(db, tmp_path / "report", trajectories=False)
    page = Page()
    page.feed(html.read_text())
    assert page.meta["viewport"] == "width=device-width, initial-scale=1"
    body = "".join(page.text)
    assert "`" not in body  # Markdown code spans were rendered, not copied
    assert "c" in page.code and ">1 200 s" in page.code
    (table,) = page.tables
    header, rows = table[0], table[1:]
    search, thesis, mission = (header.index(h) for h in ("search median [Q1, Q3]", "thesis search",
                                                          "mission median [Q1, Q3]"))
    assert thesis == search + 1  # the thesis's number sits beside the median it compares to
    by_setting = {row[0]: row for row in rows}
    assert by_setting["DRIVE_SPEED=40"][thesis] == "655.8 s*"  # thesis Table 4.3, NHC1 ("env 1")
    assert by_setting["DRIVE_SPEED=100"][thesis] == "—"  # the thesis found no hill at 100 mm/s
    interval = re.compile(rf"^({TIME}) \[({TIME}), ({TIME})\]$")
    for row in rows:
        for col in (search, mission):
            assert interval.match(row[col]), row[col]
    # 100 mm/s: no run succeeds within the cap, so the mission median is a censored bound
    n_success_100 = sum(r["outcome"] == "success" for r in runs if '"DRIVE_SPEED": 100' in r["setting_json"])
    if n_success_100 == 0:
        assert by_setting["DRIVE_SPEED=100"][mission].startswith(">1 200 s")
    # no empty plot slots: every image is an embedded PNG with a caption; the distribution of successful
    # missions is drawn only when some run succeeded
    assert page.images and all(i["src"].startswith("data:image/png;base64,") for i in page.images)
    assert all(len(i["src"]) > 2000 and i["alt"] for i in page.images)
    successes = sum(r["outcome"] == "success" for r in runs)
    has_distribution = any(i["alt"].startswith("Mission time of the successful runs") for i in page.images)
    assert has_distribution == (successes > 0)
    assert "![" in md.read_text() and "s0-success.png" in md.read_text()
