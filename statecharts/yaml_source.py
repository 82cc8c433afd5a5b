"""Reading sismic YAML with ruamel.yaml: line numbers, typed access, errors naming file:line.

Helpers of :mod:`statecharts.loader`; every malformed piece is one :class:`ChartError`.

The YAML-level limits of issue 12 (items 4 and 7) live here, each in its own function: the size,
nesting, aliases, tags, text and code of one file (:func:`read_yaml`, :func:`check_tree`, before
anything is built), names (:func:`check_name`), include names (:func:`include_path`) and the number
and nesting of states of the composed chart (:func:`check_state_limits`). The README's "Limits"
section lists them.
"""

from __future__ import annotations

import ast
import unicodedata
from pathlib import Path

from ruamel.yaml import YAML
from ruamel.yaml.comments import CommentedMap, CommentedSeq, TaggedScalar
from ruamel.yaml.error import MarkedYAMLError, YAMLError
from ruamel.yaml.scalarstring import FoldedScalarString, LiteralScalarString

from hillclimb.errors import ChartError
from statecharts.model import Condition, Contracts

CONTRACT_KEYS = ("before", "after", "always")

#: largest chart file read (bytes); the thesis controller's three files are ~20 kB together.
MAX_CHART_BYTES = 1_000_000
#: deepest nesting of YAML mappings/sequences in one file (a state level takes two: ``states:`` + item);
#: ruamel.yaml's composer is recursive, so without it a deep file is a RecursionError.
MAX_YAML_DEPTH = 64
#: most aliases (``*name``) in one file: an alias of an alias of ... is a YAML "billion laughs".
MAX_YAML_ALIASES = 100
#: the only tags a chart may carry: YAML's core schema (``!!python/...`` and local ``!tags`` are refused).
CORE_TAGS = frozenset(
    f"tag:yaml.org,2002:{t}" for t in ("str", "int", "float", "bool", "null", "seq", "map")
)
#: most states of a composed chart (includes counted) and deepest state nesting; the thesis controller
#: has 33 states, 4 levels deep.
MAX_STATES = 1000
MAX_STATE_DEPTH = 24
#: longest state/event/chart name (characters): names become C string literals, and C99 compilers need
#: only support 4095 characters in one (a transition label joins two names).
MAX_NAME_CHARS = 200
#: longest code of one guard/action/entry/exit/contract (characters; a preamble: MAX_PREAMBLE_CHARS) and
#: deepest nesting of any code's syntax tree: the checker and the C translator walk the tree recursively.
MAX_CODE_CHARS = 10_000
#: a preamble is one flat declaration per line (no deep tree to walk): a chart with ~120 commented
#: parameters and variables (improved.yaml) needs more than one guard's 10 000 characters
MAX_PREAMBLE_CHARS = 40_000
MAX_CODE_DEPTH = 64
#: the keys whose values are code (a contract item's key is its kind)
CODE_KEYS = frozenset({"on entry", "on exit", "guard", "action", "preamble", *CONTRACT_KEYS})
#: longest include name (characters); Linux refuses path components over 255 bytes (ENAMETOOLONG).
MAX_INCLUDE_CHARS = 255


def read_yaml(path: Path) -> object:
    """Round-trip-parse ``path`` (line numbers kept); :class:`ChartError` with the line on bad YAML.

    The file must be UTF-8 text of at most :data:`MAX_CHART_BYTES`, within the limits of
    :func:`check_tree`.
    """
    try:
        with path.open("rb") as stream:
            raw = stream.read(MAX_CHART_BYTES + 1)
    except OSError as exc:
        raise ChartError(f"cannot read chart: {exc.strerror or exc}", file=path) from None
    if len(raw) > MAX_CHART_BYTES:
        raise ChartError(f"chart file is larger than {MAX_CHART_BYTES} bytes", file=path)
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        at = raw[: exc.start].count(b"\n") + 1
        raise ChartError(
            f"not a UTF-8 text file (byte 0x{raw[exc.start]:02x} at offset {exc.start})", file=path, line=at
        ) from None
    try:
        # the round-trip loader constructs no Python object from a tag (it keeps it on the node for
        # check_tree) and shares aliased nodes instead of copying them
        data = YAML(typ="rt").load(text)
    except MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        line = mark.line + 1 if mark is not None else None
        raise ChartError(f"invalid YAML: {exc.problem or exc.context}", file=path, line=line) from None
    except YAMLError as exc:
        raise ChartError(f"invalid YAML: {exc}", file=path) from None
    except RecursionError:  # ruamel.yaml composes recursively: a few hundred levels exhaust the stack
        raise ChartError(f"YAML nested deeper than {MAX_YAML_DEPTH} mappings/sequences", file=path) from None
    check_tree(data, path)
    return data


def _tag(node: object) -> str | None:
    tag = getattr(node, "tag", None)
    value = getattr(tag, "value", tag)
    return None if value is None else str(value)


def check_tree(data: object, path: Path) -> None:
    """Walk a loaded chart once, iteratively, and refuse (naming the line): nesting deeper than
    :data:`MAX_YAML_DEPTH`, more than :data:`MAX_YAML_ALIASES` aliases, any tag outside
    :data:`CORE_TAGS` (``!!python/name:…`` never reaches the loader as an object), text with a control
    character (NUL, escape, …: sismic re-reads the chart as YAML, which refuses them), and code (values
    of :data:`CODE_KEYS`) longer than :data:`MAX_CODE_CHARS` (a preamble: :data:`MAX_PREAMBLE_CHARS`) or
    nested deeper than :data:`MAX_CODE_DEPTH`. Syntax errors in code are left to the chart checker."""
    seen: set[int] = set()
    aliases = 0
    stack: list[tuple[object, int, int]] = [(data, 1, 1)]
    while stack:
        node, depth, line = stack.pop()
        if id(node) in seen:  # an alias shares its node: count it, walk the node once
            aliases += 1
            if aliases > MAX_YAML_ALIASES:
                raise ChartError(f"more than {MAX_YAML_ALIASES} YAML aliases", file=path, line=line)
            continue
        seen.add(id(node))
        if depth > MAX_YAML_DEPTH:
            raise ChartError(
                f"YAML nested deeper than {MAX_YAML_DEPTH} mappings/sequences", file=path, line=line
            )
        _check_scalar(node, None, path, line)  # the collection's own tag
        if isinstance(node, CommentedSeq):
            items = [(item, node.lc.item(i)[0] + 1, None) for i, item in enumerate(node)]
        elif isinstance(node, CommentedMap):
            items = []
            for key, value in node.items():
                _check_scalar(key, None, path, yaml_line(node, key))
                items.append((value, yaml_line(node, key, value=True), key))
        else:
            continue
        for value, at, key in items:
            if isinstance(value, (CommentedMap, CommentedSeq)):
                stack.append((value, depth + 1, at))
            else:
                _check_scalar(value, key, path, at)


def _check_scalar(value: object, key: object, path: Path, line: int) -> None:
    tag = _tag(value)
    if tag is not None and tag not in CORE_TAGS:
        shown = tag.replace("tag:yaml.org,2002:", "!!")
        raise ChartError(
            f"YAML tag {shown[:80]!r} is not allowed in a chart (only plain YAML values)",
            file=path,
            line=line,
        )
    if isinstance(value, (CommentedMap, CommentedSeq)):
        return
    text = str(value) if isinstance(value, (str, TaggedScalar)) else None
    if text is None:
        return
    # only a "\0"-style escape gets here; the YAML reader refuses raw control characters
    bad = next((c for c in text if _is_control(c)), None)
    if bad is not None:
        raise ChartError(f"text contains the control character U+{ord(bad):04X}", file=path, line=line)
    if isinstance(key, str) and key in CODE_KEYS:
        _check_code(text, path, line, key)


def _code_depth(tree: ast.AST) -> int:
    """Depth of a syntax tree, iteratively (a recursive walk is what fails on a 20 000-term guard)."""
    deepest, stack = 0, [(tree, 1)]
    while stack:
        node, depth = stack.pop()
        deepest = max(deepest, depth)
        stack.extend((child, depth + 1) for child in ast.iter_child_nodes(node))
    return deepest


def _is_control(ch: str) -> bool:
    """A character no chart text may hold: controls other than tab/newline/CR, and lone surrogates."""
    return ch not in "\t\n\r" and unicodedata.category(ch) in ("Cc", "Cs")


def _check_code(code: str, path: Path, line: int, key: str) -> None:
    limit = MAX_PREAMBLE_CHARS if key == "preamble" else MAX_CODE_CHARS
    if len(code) > limit:
        raise ChartError(f"{key}: code longer than {limit} characters", file=path, line=line)
    try:
        tree = ast.parse(code.strip(), mode="exec")
    except SyntaxError:
        return  # reported with its message by the checker
    except (RecursionError, MemoryError):
        raise ChartError(f"{key}: code nested too deeply to parse", file=path, line=line) from None
    if _code_depth(tree) > MAX_CODE_DEPTH:
        raise ChartError(
            f"{key}: code nested deeper than {MAX_CODE_DEPTH} levels (split the expression)",
            file=path,
            line=line,
        )


def check_name(name: str, what: str, *, file: Path | str, line: int) -> None:
    """A state/event/chart name: at most :data:`MAX_NAME_CHARS` characters, no control characters
    (a NUL would end the name's C string; a newline its diagram label)."""
    if len(name) > MAX_NAME_CHARS:
        raise ChartError(f"{what}: name longer than {MAX_NAME_CHARS} characters", file=file, line=line)
    bad = next((ch for ch in name if unicodedata.category(ch) in ("Cc", "Cs")), None)
    if bad is not None:
        raise ChartError(
            f"{what}: name contains the control character U+{ord(bad):04X}", file=file, line=line
        )


def include_path(value: object, *, file: Path, line: int, what: str) -> Path:
    """The file an ``include:`` names, relative to the including file: a string of at most
    :data:`MAX_INCLUDE_CHARS` characters without control characters, and a path the system can look up
    (no ENAMETOOLONG traceback)."""
    if isinstance(value, (CommentedMap, CommentedSeq)) or value is None:
        raise ChartError(f"{what}: 'include' must be a file name", file=file, line=line)
    name = str(value)
    if not name.strip() or len(name) > MAX_INCLUDE_CHARS:
        raise ChartError(
            f"{what}: include name must have 1 to {MAX_INCLUDE_CHARS} characters", file=file, line=line
        )
    if any(unicodedata.category(ch) in ("Cc", "Cs") for ch in name):
        raise ChartError(f"{what}: include name contains a control character", file=file, line=line)
    target = file.parent / name
    try:
        target.resolve().is_file()
    except (OSError, ValueError) as exc:
        reason = exc.strerror if isinstance(exc, OSError) and exc.strerror else str(exc)
        raise ChartError(
            f"{what}: cannot look up included chart {name!r}: {reason}", file=file, line=line
        ) from None
    return target


def check_state_limits(count: int, depth: int, what: str, *, file: Path | str, line: int) -> None:
    """The composed chart stays within :data:`MAX_STATES` states and :data:`MAX_STATE_DEPTH` levels
    (checked as each state is added, so an include bomb stops at once)."""
    if count > MAX_STATES:
        raise ChartError(f"{what}: the chart has more than {MAX_STATES} states", file=file, line=line)
    if depth > MAX_STATE_DEPTH:
        raise ChartError(f"{what}: states nested deeper than {MAX_STATE_DEPTH} levels", file=file, line=line)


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
