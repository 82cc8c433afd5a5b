"""``hillclimb report``: Markdown and a self-contained HTML page from a results database (issue 6).

Per spec: a table per setting and world (n, success rate with Wilson 95 % interval, outcomes,
Kaplan–Meier median and IQR of mission and search time with unfinished runs censored at the cap,
restricted mean, log-rank p against the thesis default) beside the thesis's number (SPEC §6), then
success-rate bars, survival curves, mission-time distributions, and the best, median and worst runs
re-run with trace recording and drawn over their world. Both outputs are rendered from one list of
blocks, so they always say the same thing.
"""

from __future__ import annotations

import base64
import html
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from hillclimb.experiments.spec import ExperimentSpec, Setting, spec_from_json  # noqa: E402
from hillclimb.experiments.statistics import RunRecord, SettingSummary, summarise  # noqa: E402
from hillclimb.experiments.store import ResultStore  # noqa: E402
from hillclimb.experiments.thesis_tables import angle_label, thesis_result  # noqa: E402


@dataclass(frozen=True)
class Table:
    header: list[str]
    rows: list[list[str]]


@dataclass(frozen=True)
class Image:
    path: Path
    caption: str


Block = tuple[str, str] | Table | Image  # ("h2"/"h3"/"p", text) or a table or an image


def _label(setting: Setting, varying: list[str]) -> str:
    params = setting.as_dict()
    parts = []
    for name in varying or list(params):
        value = params[name]
        parts.append(
            f"{angle_label(int(value))} ({name}={value})" if name == "N_DIRECTIONS" else f"{name}={value}"
        )
    return ", ".join(parts) or "default"


def _seconds(value: float | None, cap: float) -> str:
    return f"> {cap:g}" if value is None else f"{value:.0f}"


def _quartiles(s: Any) -> str:
    return f"{_seconds(s.median, s.cap)} [{_seconds(s.q1, s.cap)}–{_seconds(s.q3, s.cap)}]"


def _record(row: dict[str, Any]) -> RunRecord:
    return RunRecord(row["outcome"], float(row["mission_time"] or 0.0), row["search_time"])


def _spec_blocks(
    spec: ExperimentSpec, spec_hash: str, runs: list[dict[str, Any]], out: Path, tag: str, trajectories: bool
) -> list[Block]:
    cap = spec.max_time
    settings = [s for s in spec.settings if any(r["setting_key"] == s.key for r in runs)]
    worlds = [w.label for w in spec.worlds if any(r["world"] == w.label for r in runs)]
    varying = [
        k
        for k in (settings[0].as_dict() if settings else {})
        if len({s.as_dict().get(k) for s in settings}) > 1
    ]
    groups = {
        (s.key, w): [_record(r) for r in runs if r["setting_key"] == s.key and r["world"] == w]
        for s in settings
        for w in worlds
    }
    summaries: dict[tuple[str, str], SettingSummary] = {}
    for s in settings:
        for w in worlds:
            base = groups.get((spec.baseline.key, w))
            if groups[(s.key, w)]:
                summaries[(s.key, w)] = summarise(
                    groups[(s.key, w)], cap=cap, baseline=None if s.key == spec.baseline.key else base
                )
    blocks: list[Block] = [
        ("h2", f"{spec.name}" + (f" — {spec.description}" if spec.description else "")),
        (
            "p",
            f"Controller `{spec.controller}`, faults `{spec.faults}`, "
            + (f"simulator `{', '.join(f'{k}={v}' for k, v in spec.sim)}`, " if spec.sim else "")
            + "start jitter "
            f"{spec.position_sd:g} m / {spec.heading_sd_deg:g}°, time cap {cap:g} s, "
            f"{len(runs)} runs (conditions hash `{spec_hash}`). Times in s; medians and "
            "IQR are Kaplan–Meier with unfinished runs censored at the cap; "
            "`> cap` = not reached. Log-rank p on mission time against the thesis "
            f"default ({_label(spec.baseline, [])}).",
        ),
    ]
    header = [
        "setting",
        "world",
        "n",
        "success [95 % CI]",
        "outcomes",
        "mission median [IQR]",
        "search median [IQR]",
        "mission RMST",
        "log-rank p",
        "thesis",
    ]
    rows = []
    for s in settings:
        for w in worlds:
            m = summaries.get((s.key, w))
            if m is None:
                continue
            outcomes = ", ".join(f"{k} {v}" for k, v in m.outcomes.items())
            p = (
                "baseline"
                if s.key == spec.baseline.key
                else ("—" if m.logrank_p is None else f"{m.logrank_p:.3g}")
            )
            rows.append(
                [
                    _label(s, varying),
                    w,
                    str(m.n),
                    f"{m.success_rate:.0%} [{m.success_low:.0%}–{m.success_high:.0%}]",
                    outcomes,
                    _quartiles(m.mission),
                    _quartiles(m.search),
                    f"{m.mission.restricted_mean:.0f}",
                    p,
                    thesis_result(s.as_dict(), w) or "",
                ]
            )
    blocks.append(Table(header, rows))
    blocks.append(
        (
            "p",
            "Thesis column: search duration of the thesis's runs (Tables 4.1–4.3), `*` = hill "
            "found but the climb failed, `—` = hill not found; two runs per setting.",
        )
    )
    labels = [_label(s, varying) for s in settings]
    blocks += _figures(settings, worlds, labels, summaries, groups, out, tag, cap)
    if trajectories:
        blocks += _trajectories(spec, runs, out, tag)
    return blocks


def _figures(
    settings: list[Setting],
    worlds: list[str],
    labels: list[str],
    summaries: dict[tuple[str, str], SettingSummary],
    groups: dict[tuple[str, str], list[RunRecord]],
    out: Path,
    tag: str,
    cap: float,
) -> list[Block]:
    width = 0.8 / max(1, len(worlds))
    fig, ax = plt.subplots(figsize=(7, 3.5))
    for wi, w in enumerate(worlds):
        xs, ys, lo, hi = [], [], [], []
        for si, s in enumerate(settings):
            m = summaries.get((s.key, w))
            if m is not None:
                xs.append(si + (wi - (len(worlds) - 1) / 2) * width)
                ys.append(m.success_rate)
                lo.append(max(0.0, m.success_rate - m.success_low))
                hi.append(max(0.0, m.success_high - m.success_rate))
        ax.bar(xs, ys, width * 0.9, yerr=[lo, hi], capsize=3, label=w)
    ax.set_xticks(range(len(settings)), labels, rotation=20, ha="right", fontsize=8)
    ax.set(ylim=(0, 1.05), ylabel="success rate", title="Success rate with Wilson 95 % interval")
    ax.legend(fontsize=8)
    bars = _save(fig, out / f"{tag}-success.png")

    fig, axes = plt.subplots(1, len(worlds), figsize=(5 * len(worlds), 3.5), squeeze=False, sharey=True)
    for ax, w in zip(axes[0], worlds, strict=True):
        for s, label in zip(settings, labels, strict=True):
            m = summaries.get((s.key, w))
            if m is not None:
                ax.step(
                    (0.0, *m.mission.times, cap),
                    (1.0, *m.mission.survival, m.mission.survival[-1]),
                    where="post",
                    label=label,
                )
        ax.set(xlim=(0, cap), ylim=(0, 1.02), xlabel="mission time (s)", title=w)
    axes[0][0].set_ylabel("P(mission not done)")
    axes[0][-1].legend(fontsize=7)
    curves = _save(fig, out / f"{tag}-survival.png")

    fig, axes = plt.subplots(1, len(worlds), figsize=(5 * len(worlds), 3.5), squeeze=False, sharey=True)
    for ax, w in zip(axes[0], worlds, strict=True):
        data = [[r.mission_time for r in groups[(s.key, w)] if r.outcome == "success"] for s in settings]
        ax.boxplot([d or [float("nan")] for d in data], showfliers=True)
        ax.set_xticks(range(1, len(settings) + 1), labels, rotation=20, ha="right", fontsize=7)
        ax.set(title=f"{w}: successful runs", ylabel="mission time (s)")
    dist = _save(fig, out / f"{tag}-mission-times.png")
    return [
        ("h3", "Plots"),
        Image(bars, "Success rate per setting"),
        Image(curves, "Kaplan–Meier curves of mission time (censored at the cap)"),
        Image(dist, "Mission time of the successful runs"),
    ]


def _save(fig: Any, path: Path) -> Path:
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)
    return path


def _trajectories(spec: ExperimentSpec, runs: list[dict[str, Any]], out: Path, tag: str) -> list[Block]:
    """Re-run the best, median and worst run (deterministic from the seed) with a trace, and draw it."""
    from hillclimb.experiments.tasks import MissionTask, load_task_world, run_missions_of

    try:
        from sim.world.picture import save_world_picture
    except ImportError:
        return [("p", "(trajectories skipped: sim.world.picture is not available)")]
    ranked = sorted(runs, key=lambda r: (r["outcome"] != "success", r["mission_time"] or 0.0, r["seed"]))
    picks = {"best": ranked[0], "median": ranked[len(ranked) // 2], "worst": ranked[-1]}
    settings = {s.key: s for s in spec.settings}
    worlds = {w.label: w for w in spec.worlds}
    blocks: list[Block] = [("h3", "Example trajectories")]
    for which, row in picks.items():
        task = MissionTask.of(spec, settings[row["setting_key"]], worlds[row["world"]], (int(row["seed"]),))
        result = run_missions_of(task, record=True)[0]
        same = "" if result.outcome == row["outcome"] else f" (re-run gave {result.outcome}!)"
        title = f"{which}: {row['world']} seed {row['seed']}, {row['outcome']}, {row['mission_time']:.0f} s"
        path = out / f"{tag}-trajectory-{which}.png"
        save_world_picture(
            load_task_world(task.world),
            path,
            trajectory=None if result.trace is None else result.trace.xy(),
            title=title,
        )
        blocks.append(Image(path, f"{title} — {row['setting_key'] or 'default setting'}{same}"))
    return blocks


def _markdown(blocks: list[Block], out: Path) -> str:
    lines = ["# hillclimb experiment report", ""]
    for b in blocks:
        if isinstance(b, Table):
            lines += ["| " + " | ".join(b.header) + " |", "|" + "---|" * len(b.header)]
            lines += ["| " + " | ".join(c.replace("|", "\\|") for c in r) + " |" for r in b.rows]
        elif isinstance(b, Image):
            lines.append(f"![{b.caption}]({b.path.relative_to(out)})")
        else:
            lines.append({"h2": "## ", "h3": "### ", "p": ""}[b[0]] + b[1])
        lines.append("")
    return "\n".join(lines)


def _html(blocks: list[Block]) -> str:
    parts = [
        "<!DOCTYPE html><html><head><meta charset='utf-8'><title>hillclimb report</title><style>"
        "body{font-family:sans-serif;max-width:75em;margin:auto}table{border-collapse:collapse;font-size:90%}"
        "td,th{border:1px solid #bbb;padding:2px 6px}img{max-width:100%}</style></head><body>",
        "<h1>hillclimb experiment report</h1>",
    ]
    for b in blocks:
        if isinstance(b, Table):
            head = "".join(f"<th>{html.escape(h)}</th>" for h in b.header)
            body = "".join(
                "<tr>" + "".join(f"<td>{html.escape(c)}</td>" for c in r) + "</tr>" for r in b.rows
            )
            parts.append(f"<table><tr>{head}</tr>{body}</table>")
        elif isinstance(b, Image):
            data = base64.b64encode(b.path.read_bytes()).decode()
            parts.append(
                f"<figure><img src='data:image/png;base64,{data}' alt='{html.escape(b.caption)}'>"
                f"<figcaption>{html.escape(b.caption)}</figcaption></figure>"
            )
        else:
            tag = {"h2": "h2", "h3": "h3", "p": "p"}[b[0]]
            parts.append(f"<{tag}>{html.escape(b[1])}</{tag}>")
    return "\n".join(parts + ["</body></html>"])


def write_report(db: str | Path, out: str | Path, *, trajectories: bool = True) -> tuple[Path, Path]:
    """Write ``report.md`` (with PNGs beside it) and a self-contained ``report.html`` into ``out``."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    blocks: list[Block] = []
    with ResultStore(db, readonly=True) as store:
        for i, (spec_hash, _name, spec_json) in enumerate(store.specs()):
            spec = spec_from_json(spec_json)
            keys, worlds = {s.key for s in spec.settings}, {w.label for w in spec.worlds}
            runs = [r for r in store.runs(spec_hash) if r["setting_key"] in keys and r["world"] in worlds]
            if runs:
                blocks += _spec_blocks(spec, spec_hash, runs, out, f"s{i}", trajectories)
    if not blocks:
        blocks = [("p", "No runs in this database.")]
    md, page = out / "report.md", out / "report.html"
    md.write_text(_markdown(blocks, out))
    page.write_text(_html(blocks))
    return md, page
