"""The replay page's data and command (issue 13): exact per-tick data, exact state/transition
timeline, chart ids, self-containment, errors, and the Jupyter reprs. The browser drives the page in
tests/test_replay_browser.py."""

from __future__ import annotations

import base64
import json
import re
import zlib
from pathlib import Path

import numpy as np
import pytest

from hillclimb.cli import main
from hillclimb.replay import chart_for_trace, replay_html
from hillclimb.replay.chart_svg import chart_picture
from hillclimb.replay.data import PHASES, events, tick_arrays, tick_phases, timeline
from runtime.sismic_controller import SismicController
from sim.config import SimConfig
from sim.mission import run_missions
from sim.trace import Trace
from sim.world.builtin import load_world

#: play pressed at the start (the template starts paused), again at 20 s (pause) and 26 s (resume)
PRESSES = (0.0, 20.0, 26.0)


@pytest.fixture(scope="module")
def short_trace(tmp_path_factory: pytest.TempPathFactory) -> tuple[Trace, Path]:
    """40 s of the thesis controller (sismic) in NHC1, with a pause from 20 s to 26 s."""
    result = run_missions(load_world("nhc1"), SismicController(1), seeds=[1], max_time=40.0,
                          config=SimConfig(play_presses=PRESSES), record=True)[0]
    assert result.trace is not None
    path = result.trace.save(tmp_path_factory.mktemp("replay") / "nhc1.npz")
    return result.trace, path


def _unpack(spec: dict[str, str]) -> np.ndarray:
    dtype = {"Int32Array": "<i4", "Int16Array": "<i2", "Uint16Array": "<u2", "Float32Array": "<f4"}
    arr = np.frombuffer(zlib.decompress(base64.b64decode(spec["data"])), dtype=dtype[spec["type"]])
    return np.cumsum(arr.astype(np.int64)) / float(spec["scale"]) if spec["delta"] == "1" else arr


def test_every_tick_is_in_the_page_data(short_trace: tuple[Trace, Path]) -> None:
    trace, _ = short_trace
    arrays = tick_arrays(trace)
    for key, col in (("x", 0), ("y", 1), ("z", 2)):
        assert np.max(np.abs(_unpack(arrays[key]) - trace.pose[:, col])) <= 0.5e-4 + 1e-12
    heading = _unpack(arrays["heading"])
    assert np.max(np.abs(np.angle(np.exp(1j * (heading - trace.pose[:, 3]))))) <= 0.5e-4 + 1e-9
    assert np.array_equal(_unpack(arrays["left"]), trace.left)
    assert np.array_equal(_unpack(arrays["wallSignal"]), trace.inputs["wallSignal"])
    bits = _unpack(arrays["bits"])
    assert np.array_equal(bits & 1, trace.inputs["bumpLeft"])
    assert np.array_equal((bits >> 1) & 1, trace.inputs["bumpRight"])
    tilt = trace.inputs["accelX"] ** 2 + trace.inputs["accelY"] ** 2
    assert np.max(np.abs(_unpack(arrays["tilt"]) - tilt)) <= 0.5e-7 + 1e-12


def test_timeline_keeps_every_state_change_and_transition(short_trace: tuple[Trace, Path]) -> None:
    trace, _ = short_trace
    line = timeline(trace, tick_phases(trace))
    rebuilt = np.repeat(line.state_index, np.diff(line.state_start + [len(trace)]))
    assert np.array_equal(rebuilt, trace.state)
    fired = [k for k, label in enumerate(trace.transitions()) if label]
    assert line.fired_tick == fired
    assert [trace.fired_labels[i] for i in line.fired_index] == [trace.transitions()[k] for k in fired]
    assert "Run->Paused Held" in trace.transitions() and "Resuming->Run History" in trace.transitions()


def test_phases_mark_the_pause(short_trace: tuple[Trace, Path]) -> None:
    trace, _ = short_trace
    phases = tick_phases(trace)
    states = trace.states()
    paused = [PHASES[p] == "paused" for p in phases]
    # paused exactly while the controller is in the pause region or resuming (controller.yaml)
    assert paused == [s in ("Paused Held", "Paused Ready", "Resuming") for s in states]
    times = trace.time[np.array(paused)]
    assert times.min() < 0.2 and any(19.9 < t < 20.2 for t in times) and times.max() < 26.5
    # the pause at 20 s is marked where it began (the one the template starts in is not)
    marks = [e for e in events(trace, phases) if e["kind"] == "pause"]
    assert [round(float(trace.time[e["tick"]])) for e in marks] == [20]


def test_bumps_are_events_at_their_rising_edge(short_trace: tuple[Trace, Path]) -> None:
    trace, _ = short_trace
    bumps = [e for e in events(trace) if e["kind"] == "bump"]
    assert bumps, "NHC1's start faces a wall: the first bump comes within 12 s"
    on = trace.inputs["bumpLeft"].astype(bool) | trace.inputs["bumpRight"].astype(bool)
    assert [e["tick"] for e in bumps] == [k for k in range(len(on)) if on[k] and (k == 0 or not on[k - 1])]


def test_chart_ids_cover_every_state_and_fired_transition(short_trace: tuple[Trace, Path]) -> None:
    trace, _ = short_trace
    model = chart_for_trace(trace)
    assert model is not None
    picture = chart_picture(model)
    ids = set(re.findall(r'<g id="(hc_[a-z]+_\d+)"', picture.svg))
    for label in trace.state_labels:
        for leaf in label.split("+"):
            assert picture.states[leaf] in ids
    for label in trace.fired_labels:
        for one in filter(None, label.split(";")):
            assert one.endswith("->") or set(picture.transitions[one]) <= ids
    assert picture.parents["Drive"] == [picture.states[s] for s in ("Search", "Run", "Controller")]


def test_page_is_self_contained(short_trace: tuple[Trace, Path]) -> None:
    trace, _ = short_trace
    page = replay_html(trace, world=load_world("nhc1"), model=chart_for_trace(trace))
    assert page.startswith("<!DOCTYPE html>") and 'name="viewport"' in page
    assert not re.search(r"<(script|img|link|iframe)[^>]*\s(src|href)=", page)
    # the only URLs are XML namespace names, which are never fetched
    urls = set(re.findall(r'https?://[^\s"\'<>)]+', page))
    assert urls <= {"http://www.w3.org/2000/svg", "http://www.w3.org/1999/xlink"}
    # the data block ends where it should: what lies before the first "</script>" is the whole JSON
    data = page.split('<script id="hc-data" type="application/json">')[1].split("</script>")[0]
    assert json.loads(data)["n"] == len(trace)


def test_replay_command(short_trace: tuple[Trace, Path], tmp_path: Path,
                        capsys: pytest.CaptureFixture[str]) -> None:
    _, path = short_trace
    out = tmp_path / "nhc1.html"
    assert main(["replay", str(path), "-o", str(out)]) == 0
    page = out.read_text(encoding="utf-8")
    assert "nhc1 · SismicController · seed 1" in page and 'class="hc-chart"' in page
    assert main(["replay", str(path), "-o", str(tmp_path / "x.png")]) == 2
    assert "expected an .html file" in capsys.readouterr().err
    (tmp_path / "a-file").write_text("")
    assert main(["replay", str(path), "-o", str(tmp_path / "a-file" / "x.html")]) == 2
    assert "cannot write the replay page" in capsys.readouterr().err
    search = Path("statecharts/charts/search.yaml").resolve()
    assert main(["replay", str(path), "-o", str(out), "--chart", str(search)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "is not a state of chart" in err and str(path) in err


def test_generated_world_needs_its_file(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    world = tmp_path / "w.yaml"
    assert main(["worlds", "generate", "--seed", "7", "-o", str(world)]) == 0
    trace = tmp_path / "t.npz"
    assert main(["run", "--world", str(world), "--max-time", "5", "--trace", str(trace), "--json"]) == 0
    capsys.readouterr()
    out = tmp_path / "r.html"
    assert main(["replay", str(trace), "-o", str(out)]) == 2
    err = capsys.readouterr().err
    assert "not built in; pass its file with --world" in err and err.count("\n") == 1
    assert main(["replay", str(trace), "-o", str(out), "--world", str(world)]) == 0
    assert out.read_text(encoding="utf-8").count('class="ramp"') == 12  # one ramp, drawn in strips
    # in a notebook the world is optional: the trajectory is drawn on a blank floor
    frame = Trace.load(trace)._repr_html_()
    assert "class=&quot;hc-chart&quot;" in frame and "class=&quot;ramp&quot;" not in frame


def test_run_writes_the_replay_of_a_c_mission(tmp_path: Path) -> None:
    out, trace = tmp_path / "c.html", tmp_path / "c.npz"
    assert main(["run", "--controller", "c", "--world", "nhc3", "--max-time", "10", "--replay", str(out),
                 "--trace", str(trace), "--param", "HILL_THRESHOLD=0.03", "--json"]) == 0
    page = out.read_text(encoding="utf-8")
    assert "nhc3 · CController · seed 1" in page
    assert '"hill":0.03' in page  # the tilt plot's threshold is the run's parameter
    # the C trace records its parameters, so a later replay composes the chart with them
    assert Trace.load(trace).metadata["params"] == {"HILL_THRESHOLD": "0.03"}
    assert main(["replay", str(trace), "-o", str(tmp_path / "again.html")]) == 0
    assert '"hill":0.03' in (tmp_path / "again.html").read_text(encoding="utf-8")
    assert main(["run", "--max-time", "1", "--replay", str(tmp_path / "c.txt")]) == 2


def test_jupyter_reprs(short_trace: tuple[Trace, Path]) -> None:
    trace, _ = short_trace
    model = chart_for_trace(trace)
    assert model is not None
    svg = model._repr_svg_()
    assert "<svg" in svg and "Test for Hill" in svg
    frame = trace._repr_html_()
    assert frame.startswith("<iframe srcdoc=") and "&lt;!DOCTYPE html&gt;" in frame


def test_an_empty_trace_is_refused(short_trace: tuple[Trace, Path]) -> None:
    from hillclimb.errors import TraceError

    trace, _ = short_trace
    empty = Trace(**{k: (v[:0] if isinstance(v, np.ndarray) else v) for k, v in trace.__dict__.items()})
    with pytest.raises(TraceError, match="no ticks"):
        replay_html(empty)
