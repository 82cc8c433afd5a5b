"""``hillclimb report``: Markdown and a self-contained HTML page from a results database (issue 6).

Per spec: a table per setting and world (n, success rate with Wilson 95 % interval, outcomes,
Kaplan–Meier median and IQR of mission and search time with unfinished runs censored at the cap,
restricted mean, log-rank p against the thesis default) beside the thesis's number (SPEC §6), then
success-rate bars, survival curves, mission-time distributions, and the best, median and worst runs
re-run with trace recording and drawn over their world. The blocks become Markdown, and the HTML page
is that Markdown rendered by markdown-it-py (CommonMark + tables) into a jinja2 page template, its images
embedded as data URIs — so both outputs always say the same thing.

Times are written ``647 s``, grouped by thousands (``1 200 s``); a bound the Kaplan–Meier curve did not
reach (unfinished runs censored at the cap) is ``>7 200 s``, so an interval reads ``[647 s, >7 200 s]``.
"""

from __future__ import annotations

import base64
import re
from collections.abc import Sequence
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


def _group(value: float) -> str:
    """``1200`` → ``1 200`` (thousands grouped by a space, as the thesis's tables are read)."""
    return f"{value:,.0f}".replace(",", " ")


def _seconds(value: float | None, cap: float) -> str:
    """A time, or ``>cap`` when the survival curve never got there (censored at the cap)."""
    return f">{_group(cap)} s" if value is None else f"{_group(value)} s"


def _quartiles(s: Any) -> str:
    return f"{_seconds(s.median, s.cap)} [{_seconds(s.q1, s.cap)}, {_seconds(s.q3, s.cap)}]"


def _thesis(value: str | None) -> str:
    """The thesis's search duration (``655.8*``) in the report's units (``655.8 s*``); ``—`` stays."""
    if value is None:
        return ""
    match = re.fullmatch(r"([0-9]+(?:\.[0-9]+)?)(\*?)", value)
    if match is None:
        return value
    number, star = match.groups()
    whole, _, frac = number.partition(".")
    return f"{_group(float(whole))}{'.' + frac if frac else ''} s{star}"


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
            f"{spec.position_sd:g} m / {spec.heading_sd_deg:g}°, time cap {_group(cap)} s, "
            f"{len(runs)} runs (conditions hash `{spec_hash}`). Medians and "
            "quartiles [Q1, Q3] are Kaplan–Meier with unfinished runs censored at the cap; "
            f"`>{_group(cap)} s` = the curve never got there. Log-rank p on mission time against the "
            f"thesis default ({_label(spec.baseline, [])}).",
        ),
    ]
    header = [
        "setting",
        "world",
        "n",
        "success [95 % CI]",
        "outcomes",
        "search median [Q1, Q3]",
        "thesis search",  # beside the measured search median it compares to
        "mission median [Q1, Q3]",
        "mission RMST",
        "log-rank p",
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
                    f"{m.success_rate:.0%} [{m.success_low:.0%}, {m.success_high:.0%}]",
                    outcomes,
                    _quartiles(m.search),
                    _thesis(thesis_result(s.as_dict(), w)),
                    _quartiles(m.mission),
                    f"{_group(m.mission.restricted_mean)} s",
                    p,
                ]
            )
    blocks.append(Table(header, rows))
    blocks.append(
        (
            "p",
            "Thesis search: search duration of the thesis's runs (Tables 4.1–4.3), to compare with "
            "the search median beside it; `*` = hill found but the climb failed, `—` = hill not "
            "found; two runs per setting (empty: the thesis has no such setting).",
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

    blocks: list[Block] = [
        ("h3", "Plots"),
        Image(bars, "Success rate per setting"),
        Image(curves, "Kaplan–Meier curves of mission time (censored at the cap)"),
    ]
    dist = _distribution(settings, worlds, labels, groups, out / f"{tag}-mission-times.png")
    if dist is None:
        blocks.append(("p", "No run succeeded, so there is no distribution of successful mission times."))
    else:
        blocks.append(Image(dist, "Mission time of the successful runs (settings without one are left out)"))
    return blocks


def _distribution(
    settings: Sequence[Setting],
    worlds: Sequence[str],
    labels: Sequence[str],
    groups: dict[tuple[str, str], list[RunRecord]],
    path: Path,
) -> Path | None:
    """Box plots of the successful runs' mission times: one panel per world with a success, one box per
    setting with a success (no empty slots); ``None`` when nothing succeeded."""
    panels = []
    for w in worlds:
        boxes = [
            (label, [r.mission_time for r in groups.get((s.key, w), []) if r.outcome == "success"])
            for s, label in zip(settings, labels, strict=True)
        ]
        boxes = [(label, data) for label, data in boxes if data]
        if boxes:
            panels.append((w, boxes))
    if not panels:
        return None
    fig, axes = plt.subplots(1, len(panels), figsize=(5 * len(panels), 3.5), squeeze=False, sharey=True)
    for ax, (w, boxes) in zip(axes[0], panels, strict=True):
        ax.boxplot([data for _label, data in boxes], showfliers=True)
        ticks = [f"{label}\n(n = {len(data)})" for label, data in boxes]
        ax.set_xticks(range(1, len(boxes) + 1), ticks, rotation=20, ha="right", fontsize=7)
        ax.set(title=f"{w}: successful runs", ylabel="mission time (s)")
    return _save(fig, path)


def _save(fig: Any, path: Path) -> Path:
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)
    return path


def _trajectories(spec: ExperimentSpec, runs: list[dict[str, Any]], out: Path, tag: str) -> list[Block]:
    """Re-run the best, median and worst run (deterministic from the seed) with a trace, and draw it."""
    from hillclimb.experiments.tasks import MissionTask, load_task_world, run_missions_of
    from runtime.trace_phases import trace_events, trace_phases
    from sim.world.picture import save_world_picture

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
        trace = result.trace
        save_world_picture(
            load_task_world(task.world),
            path,
            trajectory=None if trace is None else trace.xy(),
            title=title,
            phases=None if trace is None else trace_phases(trace),
            events=None if trace is None else trace_events(trace),
        )
        blocks.append(Image(path, f"{title} — {row['setting_key'] or 'default setting'}{same}"))
    return blocks


#: characters that would change the meaning of a table cell (emphasis, code, cell break, HTML); ``_`` and
#: brackets are safe in CommonMark here (``DRIVE_SPEED`` is intraword, ``[a, b]`` is no link)
_MD_SPECIAL = re.compile(r"([\\`*|<])")


def _md_text(text: str) -> str:
    """Table cell text as literal Markdown (``655.8 s*`` must not start an emphasis)."""
    return _MD_SPECIAL.sub(r"\\\1", text)


def _markdown(blocks: list[Block], out: Path) -> str:
    lines = ["# hillclimb experiment report", ""]
    for b in blocks:
        if isinstance(b, Table):
            lines += ["| " + " | ".join(_md_text(h) for h in b.header) + " |", "|" + "---|" * len(b.header)]
            lines += ["| " + " | ".join(_md_text(c) for c in r) + " |" for r in b.rows]
        elif isinstance(b, Image):
            lines.append(f'![{_md_text(b.caption)}]({b.path.relative_to(out).as_posix()} "{b.caption}")')
            lines += ["", f"*{_md_text(b.caption)}*"]
        else:
            lines.append({"h2": "## ", "h3": "### ", "p": ""}[b[0]] + b[1])
        lines.append("")
    return "\n".join(lines)


def _embedded_image(self: Any, tokens: Any, idx: int, options: Any, env: dict[str, Any]) -> str:
    """markdown-it render rule: an image as a data URI read from the report folder (self-contained)."""
    from markupsafe import escape

    token = tokens[idx]
    data = base64.b64encode((env["folder"] / str(token.attrGet("src"))).read_bytes()).decode()
    alt = self.renderInlineAsText(token.children or [], options, env)
    return f'<img src="data:image/png;base64,{data}" alt="{escape(alt)}">'


def _html(markdown: str, out: Path) -> str:
    """The report page: the Markdown rendered by markdown-it-py into ``templates/report.html.j2``."""
    import jinja2
    from markdown_it import MarkdownIt

    md = MarkdownIt("commonmark", {"html": False}).enable("table")
    md.add_render_rule("image", _embedded_image)
    body = md.render(markdown, {"folder": out})
    env = jinja2.Environment(
        loader=jinja2.FileSystemLoader(Path(__file__).resolve().parent / "templates"),
        autoescape=jinja2.select_autoescape(["html", "j2"]),
        keep_trailing_newline=True,
    )
    return env.get_template("report.html.j2").render(title="hillclimb experiment report", body=body)


def write_report(db: str | Path, out: str | Path, *, trajectories: bool = True) -> tuple[Path, Path]:
    """Write ``report.md`` (with PNGs beside it) and a self-contained ``report.html`` into ``out``."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    from hillclimb.experiments.tune_report import study_blocks

    blocks, tuned = study_blocks(db, out)  # `hillclimb tune` studies; their training specs are in them
    with ResultStore(db, readonly=True) as store:
        for i, (spec_hash, name, spec_json) in enumerate(store.specs()):
            if name in tuned:
                continue
            spec = spec_from_json(spec_json)
            keys, worlds = {s.key for s in spec.settings}, {w.label for w in spec.worlds}
            runs = [r for r in store.runs(spec_hash) if r["setting_key"] in keys and r["world"] in worlds]
            if runs:
                blocks += _spec_blocks(spec, spec_hash, runs, out, f"s{i}", trajectories)
    if not blocks:
        blocks = [("p", "No runs in this database.")]
    md, page = out / "report.md", out / "report.html"
    markdown = _markdown(blocks, out)
    md.write_text(markdown, encoding="utf-8")
    page.write_text(_html(markdown, out), encoding="utf-8")
    return md, page
