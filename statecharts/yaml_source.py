"""Reading sismic YAML with ruamel.yaml: line numbers, typed access, errors naming file:line.

Helpers of :mod:`statecharts.loader`; every malformed piece is one :class:`ChartError`.
"""

from __future__ import annotations

from pathlib import Path

from ruamel.yaml import YAML
from ruamel.yaml.comments import CommentedMap, CommentedSeq
from ruamel.yaml.error import MarkedYAMLError, YAMLError
from ruamel.yaml.scalarstring import FoldedScalarString, LiteralScalarString

from hillclimb.errors import ChartError
from statecharts.model import Condition, Contracts

CONTRACT_KEYS = ("before", "after", "always")


def read_yaml(path: Path) -> object:
    """Round-trip-parse ``path`` (line numbers kept); :class:`ChartError` with the line on bad YAML."""
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as exc:
        raise ChartError(f"cannot read chart: {exc.strerror or exc}", file=path) from None
    try:
        return YAML(typ="rt").load(text)
    except MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        line = mark.line + 1 if mark is not None else None
        raise ChartError(f"invalid YAML: {exc.problem or exc.context}", file=path, line=line) from None
    except YAMLError as exc:
        raise ChartError(f"invalid YAML: {exc}", file=path) from None


def yaml_line(node: object, key: str | None = None, *, value: bool = False) -> int:
    """1-based line of a mapping (or of one of its keys / values)."""
    lc = getattr(node, "lc", None)
    if lc is None:
        return 1
    if key is None:
        return lc.line + 1
    pos = lc.value(key) if value else lc.key(key)
    return pos[0] + 1


def code_line(node: CommentedMap, key: str) -> int:
    """YAML line of the first code line of ``node[key]`` (block scalars start below their ``|``)."""
    line = yaml_line(node, key, value=True)
    return line + 1 if isinstance(node[key], (LiteralScalarString, FoldedScalarString)) else line


def checked_mapping(node: object, what: str, *, file: Path, line: int, keys: tuple[str, ...]) -> CommentedMap:
    if not isinstance(node, CommentedMap):
        raise ChartError(f"{what}: expected a mapping", file=file, line=line)
    for key in node:
        if key not in keys:
            raise ChartError(
                f"{what}: unknown key {key!r} (expected one of: {', '.join(keys)})",
                file=file,
                line=yaml_line(node, key),
            )
    return node


def scalar_text(node: CommentedMap, key: str, what: str, *, file: Path) -> str | None:
    value = node.get(key)
    if value is None:
        return None
    if isinstance(value, (CommentedMap, CommentedSeq)):
        raise ChartError(f"{what}: {key!r} must be a string", file=file, line=yaml_line(node, key))
    return str(value).strip() or None


def sequence(node: CommentedMap, key: str, what: str, *, file: Path) -> CommentedSeq:
    value = node.get(key)
    if value is None:
        return CommentedSeq()
    if not isinstance(value, CommentedSeq):
        raise ChartError(f"{what}: {key!r} must be a list", file=file, line=yaml_line(node, key))
    return value


def read_contracts(node: CommentedMap, what: str, *, file: Path) -> Contracts:
    groups: dict[str, list[Condition]] = {k: [] for k in CONTRACT_KEYS}
    seq = sequence(node, "contract", what, file=file)
    for i, item in enumerate(seq):
        line = seq.lc.item(i)[0] + 1
        item = checked_mapping(item, f"{what}: contract", file=file, line=line, keys=CONTRACT_KEYS)
        if len(item) != 1:
            raise ChartError(
                f"{what}: each contract item has exactly one of before/after/always", file=file, line=line
            )
        ((kind, code),) = item.items()
        try:
            compile(str(code).strip(), "<contract>", "eval")
        except SyntaxError as exc:
            raise ChartError(
                f"{what}: contract {kind}: invalid Python expression ({exc.msg})", file=file, line=line
            ) from None
        groups[kind].append(Condition(str(code).strip(), line, str(file)))
    return Contracts(tuple(groups["before"]), tuple(groups["after"]), tuple(groups["always"]))
