"""Issue 12 item 3 and the "equivalent suites" of its done-when: hostile CyberSim XML (entity bombs,
XXE, scene paths leaving the environment's folder, truncated files, huge numbers) and hostile world YAML
give one :class:`WorldError` each — no traceback, no hang, nothing read from outside the folder and
nothing of a file's content echoed."""

from __future__ import annotations

import random
import re
import shutil
import socket
from pathlib import Path

import pytest

from hillclimb.errors import WorldError
from sim.world.cybersim import import_cybersim
from sim.world.format import load_world_file
from tests.conftest import cybersim_file

REPO = Path(__file__).resolve().parent.parent
WORLDS = REPO / "sim" / "worlds"
#: a word of a file outside every environment folder, which no error may echo
SECRET = Path("/etc/hostname")

BOMB = """<?xml version="1.0"?>
<!DOCTYPE lolz [
<!ENTITY a "aaaaaaaaaa">
<!ENTITY b "&a;&a;&a;&a;&a;&a;&a;&a;&a;&a;"><!ENTITY c "&b;&b;&b;&b;&b;&b;&b;&b;&b;&b;">
<!ENTITY d "&c;&c;&c;&c;&c;&c;&c;&c;&c;&c;"><!ENTITY e "&d;&d;&d;&d;&d;&d;&d;&d;&d;&d;">
<!ENTITY f "&e;&e;&e;&e;&e;&e;&e;&e;&e;&e;"><!ENTITY g "&f;&f;&f;&f;&f;&f;&f;&f;&f;&f;">
<!ENTITY h "&g;&g;&g;&g;&g;&g;&g;&g;&g;&g;"><!ENTITY i "&h;&h;&h;&h;&h;&h;&h;&h;&h;&h;">
]>
<LVData><Cluster><Name>&i;</Name></Cluster></LVData>
"""
XXE = f"""<?xml version="1.0"?>
<!DOCTYPE x [<!ENTITY xxe SYSTEM "file://{SECRET}">]>
<LVData><Cluster><Name>&xxe;</Name></Cluster></LVData>
"""
XXE_PARAMETER = f"""<?xml version="1.0"?>
<!DOCTYPE x [<!ENTITY % p SYSTEM "file://{SECRET}"> %p;]>
<LVData></LVData>
"""
EXTERNAL_DTD = f"""<?xml version="1.0"?>
<!DOCTYPE LVData SYSTEM "file://{SECRET}">
<LVData></LVData>
"""


def _secret_words() -> list[str]:
    try:
        words = SECRET.read_text().split()
    except OSError:
        words = []
    return [w for w in words + [socket.gethostname()] if len(w) >= 4]


def _assert_no_secret(message: str) -> None:
    for word in _secret_words():
        assert word not in message, f"error echoes content of {SECRET}: {message}"


@pytest.mark.parametrize(
    ("text", "message"),
    [
        (BOMB, "entity declarations are not allowed"),
        (XXE, "entity declarations are not allowed"),
        (XXE_PARAMETER, "entity declarations are not allowed"),
        (EXTERNAL_DTD, "external references are not allowed"),
        ("<LVData><Cluster><Name>x</Name>", "malformed XML"),
        ("\x00\x01 not xml", "malformed XML"),
        ("", "malformed XML"),
    ],
    ids=["billion-laughs", "xxe", "xxe-parameter", "external-dtd", "truncated", "binary", "empty"],
)
def test_hostile_xml_is_one_clear_error(tmp_path: Path, text: str, message: str) -> None:
    xml = tmp_path / "Environment - hostile.xml"
    xml.write_text(text)
    with pytest.raises(WorldError, match=message) as err:
        import_cybersim(xml)
    assert err.value.location.file == str(xml)
    _assert_no_secret(str(err.value))


def _environment(tmp_path: Path, scene: str) -> Path:
    """The real nhc1 environment copied to ``tmp_path`` with its scene path replaced by ``scene``."""
    src = cybersim_file("nhc1")
    shutil.copytree(src.parent / (src.stem + "RSC"), tmp_path / (src.stem + "RSC"))
    text = src.read_text(encoding="utf-8")
    written = "Environment - Navigation and Hill Climb 1RSC\\stl\\robot scene.stl"
    assert written in text
    out = tmp_path / src.name
    out.write_text(text.replace(written, scene), encoding="utf-8")
    return out


@pytest.mark.parametrize(
    "scene",
    [
        "..\\..\\..\\..\\..\\..\\..\\..\\etc\\hostname",
        "Environment - Navigation and Hill Climb 1RSC\\..\\..\\..\\..\\..\\..\\etc\\hostname",
        "/etc/hostname",
        "C:\\Windows\\win.ini",
        "\\\\server\\share\\scene.stl",
        "\\etc\\hostname",
    ],
)
def test_scene_paths_stay_inside_the_environment_folder(tmp_path: Path, scene: str) -> None:
    xml = _environment(tmp_path, scene)
    with pytest.raises(WorldError, match="must be relative to the environment's folder") as err:
        import_cybersim(xml)
    assert err.value.location.line is not None and "Model File" in (err.value.location.field or "")
    _assert_no_secret(str(err.value))


def test_a_symlink_out_of_the_folder_is_refused(tmp_path: Path) -> None:
    outside = tmp_path / "outside"
    outside.mkdir()
    (outside / "scene.stl").symlink_to(SECRET)
    env = tmp_path / "env"
    env.mkdir()
    xml = _environment(env, "link\\scene.stl")
    (env / "link").symlink_to(outside, target_is_directory=True)
    with pytest.raises(WorldError, match="outside the environment's folder"):
        import_cybersim(xml)
    # the unmodified environment still imports from its own folder
    world, _warnings = import_cybersim(
        _environment(tmp_path / "plain", "Environment - Navigation and Hill Climb 1RSC\\stl\\robot scene.stl")
    )
    assert world.solids and world.boxes


_NUMBER = re.compile(r"<Val>(-?[0-9.]+)</Val>")


def _mutants(text: str, n: int, seed: int) -> list[str]:
    """Seeded mutants of an LVData text: truncations, dropped lines, and numbers replaced by hostile
    values (huge, non-finite, non-numeric, negative)."""
    rng = random.Random(seed)
    spans = [m.span(1) for m in _NUMBER.finditer(text)]
    lines = text.splitlines(keepends=True)
    hostile = ["1e400", "-1e400", "nan", "inf", "1e30", "-1e30", "0", "-1", "1e-320", "x", "", "9" * 400]
    out = []
    for k in range(n):
        kind = k % 3
        if kind == 0:
            out.append(text[: rng.randrange(len(text))])
        elif kind == 1:
            drop = rng.randrange(len(lines))
            out.append("".join(lines[:drop] + lines[drop + 1 :]))
        else:
            a, b = spans[rng.randrange(len(spans))]
            out.append(text[:a] + rng.choice(hostile) + text[b:])
    return out


def test_mutated_cybersim_files_import_or_fail_cleanly(tmp_path: Path) -> None:
    """60 seeded mutants of nhc1: each either imports or raises one WorldError naming the file."""
    src = cybersim_file("nhc1")
    shutil.copytree(src.parent / (src.stem + "RSC"), tmp_path / (src.stem + "RSC"))
    outcomes = {"imported": 0, "refused": 0}
    for i, text in enumerate(_mutants(src.read_text(encoding="utf-8"), 60, seed=12)):
        xml = tmp_path / src.name
        xml.write_text(text, encoding="utf-8")
        try:
            import_cybersim(xml)
            outcomes["imported"] += 1
        except WorldError as exc:
            assert exc.location.file is not None, f"mutant {i}: {exc}"
            outcomes["refused"] += 1
    assert outcomes["refused"] >= 20 and sum(outcomes.values()) == 60  # truncations all fail


HOSTILE_WORLDS = {
    "python-tag": "name: x\nrobot: !!python/object/apply:os.system ['touch {canary}']\n",
    "alias-bomb": "a: &a [x, x, x, x, x, x, x, x, x]\nb: &b [*a, *a, *a, *a, *a, *a, *a, *a, *a]\n"
    "c: &c [*b, *b, *b, *b, *b, *b, *b, *b, *b]\nd: &d [*c, *c, *c, *c, *c, *c, *c, *c, *c]\n"
    "e: [*d, *d, *d, *d, *d, *d, *d, *d, *d]\n",
    "deep": "name: " + "[" * 1200 + "]" * 1200 + "\n",
    "truncated": None,
    "huge-number": None,
    "not-utf8": None,
}


@pytest.mark.parametrize("case", sorted(HOSTILE_WORLDS))
def test_hostile_world_files_are_one_clear_error(tmp_path: Path, case: str) -> None:
    canary = tmp_path / "canary"
    good = (WORLDS / "nhc1.yaml").read_text()
    path = tmp_path / "world.yaml"
    text = HOSTILE_WORLDS[case]
    if case == "truncated":
        path.write_text(good[: good.index("start: {") + 12])
    elif case == "huge-number":
        assert "x: 2.79142," in good
        path.write_text(good.replace("x: 2.79142,", "x: 1e400,"))
    elif case == "not-utf8":
        path.write_bytes(b"\xff\xfe" + good.encode("utf-16-le"))
    else:
        path.write_text(text.format(canary=canary) if text else "")
    with pytest.raises(WorldError) as err:
        load_world_file(path)
    assert err.value.location.file == str(path)
    assert not canary.exists()


def _world_mutants(n: int, seed: int) -> list[tuple[str, str]]:
    """Seeded text mutants of the built-in world files: a line dropped or duplicated, a truncation, a
    number replaced by a hostile one."""
    rng = random.Random(seed)
    files = sorted(WORLDS.glob("*.yaml"))
    hostile = ["1e400", "-1e400", ".nan", ".inf", "1e30", "-1e30", "0", "-1", "1e-320", "x", "[]", "9" * 400]
    number = re.compile(r"(?<![\w.])-?\d+\.\d+(?![\w.])")
    out = []
    for k in range(n):
        src = files[k % len(files)]
        text = src.read_text()
        lines = text.splitlines(keepends=True)
        i = rng.randrange(len(lines))
        kind = k % 4
        if kind == 0:
            new = "".join(lines[:i] + lines[i + 1 :])
        elif kind == 1:
            new = "".join(lines[:i] + [lines[i]] + lines[i:])
        elif kind == 2:
            new = text[: rng.randrange(len(text))]
        else:
            spans = [m.span() for m in number.finditer(text)]
            a, b = spans[rng.randrange(len(spans))]
            new = text[:a] + rng.choice(hostile) + text[b:]
        out.append((f"mutant {k} of {src.name}", new))
    return out


def test_mutated_world_files_load_and_simulate_or_fail_cleanly(tmp_path: Path) -> None:
    """60 seeded mutants of the built-in worlds: each loads and runs a 2 s bounce mission, or is one
    WorldError/SimulationError naming the file — never another exception."""
    from hillclimb.errors import SimulationError
    from sim.controllers import create_controller
    from sim.mission import run_missions

    loaded = refused = 0
    for label, text in _world_mutants(60, seed=12):
        path = tmp_path / "world.yaml"
        path.write_text(text)
        try:
            world = load_world_file(path)
        except WorldError as exc:
            assert exc.location.file == str(path), f"{label}: {exc}"
            refused += 1
            continue
        try:
            (result,) = run_missions(world, create_controller("bounce", n=1), seeds=[1], max_time=2.0)
        except SimulationError as exc:  # a world the simulator refuses, with its reason
            refused += 1
            assert str(exc), label
            continue
        assert result.outcome in ("running", "timeout", "fell", "stuck", "error", "success", "false_hill",
                                  "climb_failed"), label
        assert result.outcome != "error", f"{label}: {result.detail}"
        loaded += 1
    assert loaded >= 10 and refused >= 10 and loaded + refused == 60


@pytest.mark.parametrize(
    ("start", "message"),
    [
        ("{x: 3.42, y: 3.05, heading_deg: 0.0}", "the start (3.42, 3.05) is inside solid 'block-1'"),
        ("{x: 0.2, y: 3.0, heading_deg: 0.0}", "at the start (0.2, 3) overlaps solid 'wall-1' (0.097 m"),
    ],
    ids=["centre-inside-a-block", "body-over-a-wall"],
)
def test_a_start_in_or_against_a_solid_is_one_clear_error(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], start: str, message: str
) -> None:
    """A robot cannot start inside a block (and the wall IR assumes it never is, sim/scene.py), nor with
    its body over one (the first step would push it out, a jump no wheel made): the file and the line of
    ``start`` in one message, from the loader and from the CLI."""
    from hillclimb.cli import main

    good = (WORLDS / "nhc1.yaml").read_text()
    old = "start: {x: 2.79142, y: 0.918, heading_deg: 90.0}"
    assert old in good
    path = tmp_path / "world.yaml"
    path.write_text(good.replace(old, f"start: {start}"))
    with pytest.raises(WorldError) as err:
        load_world_file(path)
    assert message in str(err.value)
    assert err.value.location.file == str(path)
    assert err.value.location.line == good.splitlines().index(old) + 1
    code = main(["show", str(path), "-o", str(tmp_path / "w.png")])
    out, err_text = capsys.readouterr()
    assert code != 0 and message in err_text and "Traceback" not in out + err_text
    assert len(err_text.strip().splitlines()) == 1
    assert not (tmp_path / "w.png").exists()


def test_a_cybersim_robot_placed_in_a_block_is_one_clear_error(tmp_path: Path) -> None:
    """The same rule on import: NHC1's robot moved into its blocks names the file and the robot's line."""
    src = cybersim_file("nhc1")
    text = src.read_text(encoding="utf-8")
    robot = text.index("ODESimulator_iRobot_Create.lvclass")
    at = text.index("<Val>2.79142</Val>", robot)
    moved = text[:at] + "<Val>3.42</Val>" + text[at + len("<Val>2.79142</Val>"):]
    at = moved.index("<Val>0.91800</Val>", robot)
    moved = moved[:at] + "<Val>3.05</Val>" + moved[at + len("<Val>0.91800</Val>"):]
    xml = tmp_path / src.name
    xml.write_text(moved, encoding="utf-8")
    resources = src.parent / (src.stem + "RSC")
    if resources.is_dir():
        shutil.copytree(resources, tmp_path / resources.name)
    with pytest.raises(WorldError) as err:
        import_cybersim(xml)
    assert "is inside solid" in str(err.value) and err.value.location.file == str(xml)
    assert err.value.location.line is not None and err.value.location.line < moved.count("\n", 0, robot) + 2
    import_cybersim(src)  # the file as shipped imports
