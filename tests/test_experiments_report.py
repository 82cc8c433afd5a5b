"""Report from a results database: tables beside the thesis's numbers, embedded plots."""

from __future__ import annotations

import json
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
    # 20 mm/s on nhc1: 3 of 4 succeed at 200, 400, 600 s → KM median 400, IQR 200–600; thesis 1021
    line = next(x for x in text.splitlines() if x.startswith("| DRIVE_SPEED=20 | nhc1 |"))
    assert "| 4 | 75% [30%–95%] | success 3, timeout 1 | 400 [200–600] |" in line
    assert line.endswith("| 1021 |")
    base = next(x for x in text.splitlines() if x.startswith("| DRIVE_SPEED=40 | nhc3 |"))
    assert "| > 7200 [200–> 7200] |" in base and "| baseline | 1453* |" in base
    assert (tmp_path / "report" / "s0-survival.png").is_file()
    page = html.read_text()
    assert page.count("data:image/png;base64,") == 3 and "1453*" in page
