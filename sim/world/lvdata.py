"""A small reader for LabVIEW ``LVData`` XML (what CyberSim saves environments as), keeping line numbers.

LVData is a tree of typed elements (``Cluster``, ``Array``, ``Object``, ``SGL``, ``String``, ``Path``,
``Boolean``…), each with a ``<Name>`` child and, for scalars, a ``<Val>``. ``Object`` elements also carry
a ``<Class>`` such as ``NI_Robotics_Simulator.lvlib:3D_Physics_Box.lvclass``. Values are SGL (float32)
printed with 5 decimals, so angles in radians are only good to about ±5·10⁻⁶ rad.
"""

from __future__ import annotations

import math
import xml.parsers.expat
from dataclasses import dataclass, field
from pathlib import Path

from hillclimb.errors import WorldError


@dataclass
class Node:
    """One XML element with the line it starts on."""

    tag: str
    line: int
    children: list[Node] = field(default_factory=list)
    text: str = ""

    @property
    def name(self) -> str:
        """The text of the ``<Name>`` child ('' when absent)."""
        for ch in self.children:
            if ch.tag == "Name":
                return ch.text.strip()
        return ""

    @property
    def lv_class(self) -> str:
        """Short class of an ``Object``: ``3D_Physics_Box`` for ``…lvlib:3D_Physics_Box.lvclass``."""
        for ch in self.children:
            if ch.tag == "Class":
                full = ch.text.strip()
                return full.rsplit(":", 1)[-1].removesuffix(".lvclass")
        return ""

    def elements(self, tag: str | None = None) -> list[Node]:
        """Children that are values (everything but the ``Name``/``Class``/… bookkeeping elements)."""
        skip = {"Name", "Val", "Class", "Version", "NumElts", "NumLevels", "Dimsize"}
        return [c for c in self.children if c.tag not in skip and (tag is None or c.tag == tag)]

    def child(self, name: str) -> Node | None:
        """The first value child whose ``<Name>`` is ``name``."""
        for ch in self.elements():
            if ch.name == name:
                return ch
        return None

    def value(self) -> str:
        for ch in self.children:
            if ch.tag == "Val":
                return ch.text.strip()
        return ""


class LVDocument:
    """A parsed LVData file; the accessors raise :class:`WorldError` naming the file, line and field."""

    def __init__(self, path: str | Path) -> None:
        self.path = Path(path)
        try:
            data = self.path.read_bytes()
        except OSError as exc:
            raise WorldError(f"cannot read CyberSim environment: {exc.strerror}", file=self.path) from None
        self.root = _parse(data, self.path)
        if self.root.tag != "LVData":
            raise WorldError(
                f"not a CyberSim environment: root element is <{self.root.tag}>, expected <LVData>",
                file=self.path,
                line=self.root.line,
            )

    def require(self, node: Node, name: str, *, where: str) -> Node:
        found = node.child(name)
        if found is None:
            raise WorldError(f"missing element {name!r}", file=self.path, line=node.line, field=where)
        return found

    def number(self, node: Node, name: str, *, where: str) -> float:
        el = self.require(node, name, where=where)
        text = el.value()
        try:
            val = float(text)
        except ValueError:
            raise WorldError(
                f"expected a number, found {text!r}", file=self.path, line=el.line, field=f"{where}.{name}"
            ) from None
        if not math.isfinite(val):
            raise WorldError(
                f"expected a finite number, found {text!r}",
                file=self.path,
                line=el.line,
                field=f"{where}.{name}",
            )
        return val

    def vector(self, node: Node, name: str, *, where: str) -> tuple[float, float, float]:
        el = self.require(node, name, where=where)
        return (
            self.number(el, "X", where=f"{where}.{name}"),
            self.number(el, "Y", where=f"{where}.{name}"),
            self.number(el, "Z", where=f"{where}.{name}"),
        )

    def rotation(self, node: Node, *, where: str) -> tuple[tuple[float, float, float], float]:
        """``Rotation`` cluster: (axis, angle in radians)."""
        el = self.require(node, "Rotation", where=where)
        axis = self.vector(el, "Axis", where=f"{where}.Rotation")
        return axis, self.number(el, "Angle", where=f"{where}.Rotation")

    def text(self, node: Node, name: str, *, where: str, default: str | None = None) -> str:
        el = node.child(name)
        if el is None:
            if default is not None:
                return default
            raise WorldError(f"missing element {name!r}", file=self.path, line=node.line, field=where)
        return el.value()

    def flag(self, node: Node, name: str, *, where: str) -> bool:
        el = self.require(node, name, where=where)
        text = el.value()
        if text not in ("0", "1"):
            raise WorldError(
                f"expected 0 or 1, found {text!r}", file=self.path, line=el.line, field=f"{where}.{name}"
            )
        return text == "1"


def _parse(data: bytes, path: Path) -> Node:
    parser = xml.parsers.expat.ParserCreate()
    stack: list[Node] = []
    roots: list[Node] = []

    def start(tag: str, _attrs: dict[str, str]) -> None:
        node = Node(tag=tag, line=parser.CurrentLineNumber)
        (stack[-1].children if stack else roots).append(node)
        stack.append(node)

    def end(_tag: str) -> None:
        stack.pop()

    def chars(text: str) -> None:
        if stack:
            stack[-1].text += text

    parser.StartElementHandler = start
    parser.EndElementHandler = end
    parser.CharacterDataHandler = chars
    try:
        parser.Parse(data, True)
    except xml.parsers.expat.ExpatError as exc:
        raise WorldError(
            f"malformed XML: {xml.parsers.expat.ErrorString(exc.code)} (column {exc.offset + 1})",
            file=path,
            line=exc.lineno,
        ) from None
    if not roots:
        raise WorldError("malformed XML: no root element", file=path, line=1)
    return roots[0]
