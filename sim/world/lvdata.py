"""A small reader for LabVIEW ``LVData`` XML (what CyberSim saves environments as), keeping line numbers.

LVData is a tree of typed elements (``Cluster``, ``Array``, ``Object``, ``SGL``, ``String``, ``Path``,
``Boolean``…), each with a ``<Name>`` child and, for scalars, a ``<Val>``. ``Object`` elements also carry
a ``<Class>`` such as ``NI_Robotics_Simulator.lvlib:3D_Physics_Box.lvclass``. Values are SGL (float32)
printed with 5 decimals, so angles in radians are only good to about ±5·10⁻⁶ rad.

Parsing goes through defusedxml's SAX parser (issue 12 item 3): a file that declares entities (the
"billion laughs" bomb) or refers to external ones (XXE) is one :class:`WorldError`, at once; external
entities are never resolved. CyberSim never writes a DTD or an entity.
"""

from __future__ import annotations

import io
import math
import xml.sax
import xml.sax.handler
from dataclasses import dataclass, field
from pathlib import Path

import defusedxml
import defusedxml.sax

from hillclimb.errors import WorldError

#: largest environment file read (bytes); CyberSim's own are ~90 kB.
MAX_XML_BYTES = 20_000_000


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
            with self.path.open("rb") as stream:
                data = stream.read(MAX_XML_BYTES + 1)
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


class _TreeBuilder(xml.sax.handler.ContentHandler):
    """SAX events → :class:`Node` tree with line numbers (text gathered in parts: no quadratic ``+=``)."""

    def __init__(self) -> None:
        super().__init__()
        self.stack: list[tuple[Node, list[str]]] = []
        self.roots: list[Node] = []
        self.locator: xml.sax.xmlreader.Locator | None = None

    def setDocumentLocator(self, locator: xml.sax.xmlreader.Locator) -> None:  # noqa: N802 - SAX API
        self.locator = locator

    def startElement(self, name: str, attrs: object) -> None:  # noqa: N802 - SAX API
        line = (self.locator.getLineNumber() or 0) if self.locator is not None else 0
        node = Node(tag=name, line=line)
        (self.stack[-1][0].children if self.stack else self.roots).append(node)
        self.stack.append((node, []))

    def endElement(self, name: str) -> None:  # noqa: N802 - SAX API
        node, parts = self.stack.pop()
        node.text = "".join(parts)

    def characters(self, content: str) -> None:
        if self.stack:
            self.stack[-1][1].append(content)


def _parse(data: bytes, path: Path) -> Node:
    if len(data) > MAX_XML_BYTES:
        raise WorldError(f"CyberSim environment is larger than {MAX_XML_BYTES} bytes", file=path)
    builder = _TreeBuilder()
    parser = defusedxml.sax.make_parser()  # forbids entity declarations and external references
    parser.setContentHandler(builder)
    try:
        parser.parse(io.BytesIO(data))
    except defusedxml.EntitiesForbidden:
        raise WorldError(
            "XML entity declarations are not allowed (CyberSim environments have none; refused "
            "to expand them)",
            file=path,
            line=_line(builder),
        ) from None
    except (defusedxml.ExternalReferenceForbidden, defusedxml.DTDForbidden, defusedxml.NotSupportedError):
        raise WorldError(
            "XML external references are not allowed (never resolved)", file=path, line=_line(builder)
        ) from None
    except xml.sax.SAXParseException as exc:
        raise WorldError(
            f"malformed XML: {exc.getMessage()} (column {(exc.getColumnNumber() or 0) + 1})",
            file=path,
            line=exc.getLineNumber(),
        ) from None
    if not builder.roots:
        raise WorldError("malformed XML: no root element", file=path, line=1)
    return builder.roots[0]


def _line(builder: _TreeBuilder) -> int | None:
    return builder.locator.getLineNumber() if builder.locator is not None else None
