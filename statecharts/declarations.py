"""Typed preamble declarations (chart convention 2) and ``--param`` overrides.

The preamble holds only assignments of literals: ``NAME: type = literal``, ``type`` one of ``int``,
``float``, ``bool``, or plain sismic ``name = literal`` whose type is the literal's (``x = 0`` is an
``int``, ``limit = 2.5`` a ``float``, ``flag = False`` a ``bool``; issue 10 item 1). UPPER_CASE
names are parameters, lower_case names variables. A trailing
comment documents unit/source and may give a closed range ``[lo, hi]`` used by the checker and the
C generator, e.g. ``DRIVE_SPEED: int = 40  # mm/s [1, 500] (thesis 4.3)``.
"""

from __future__ import annotations

import ast
import io
import math
import re
import tokenize
from collections.abc import Mapping
from dataclasses import replace

from hillclimb.errors import ChartError, ParameterError
from statecharts.model import ChartType, Declaration, Finding, Value

_TYPES: dict[str, type] = {"int": int, "float": float, "bool": bool}
_RANGE = re.compile(r"\[\s*([-+0-9.eE]+)\s*,\s*([-+0-9.eE]+)\s*\]")


def _comments(text: str) -> dict[int, str]:
    """Trailing comments by 1-based preamble line."""
    out: dict[int, str] = {}
    try:
        for tok in tokenize.generate_tokens(io.StringIO(text).readline):
            if tok.type == tokenize.COMMENT:
                out[tok.start[0]] = tok.string.lstrip("#").strip()
    except (tokenize.TokenError, SyntaxError):
        pass  # ast.parse reports the syntax error with its line
    return out


def _literal(node: ast.expr) -> object:
    """Value of a literal, allowing a leading sign; raises ValueError for anything else."""
    if isinstance(node, ast.UnaryOp) and isinstance(node.op, (ast.USub, ast.UAdd)):
        inner = _literal(node.operand)
        if isinstance(inner, bool) or not isinstance(inner, (int, float)):
            raise ValueError
        return -inner if isinstance(node.op, ast.USub) else inner
    if isinstance(node, ast.Constant) and isinstance(node.value, (int, float, bool)):
        return node.value
    raise ValueError


#: the C type of an ``int`` (generator/c_expressions.py): every int value a chart holds must fit it
INT64_RANGE = (-(2**63), 2**63 - 1)


def _coerce(value: object, ctype: str) -> Value | None:
    """``value`` as ``ctype`` if it is a faithful literal of it (ints are fine for floats)."""
    if ctype == "bool":
        return value if isinstance(value, bool) else None
    if isinstance(value, bool):
        return None
    if ctype == "int":
        return value if isinstance(value, int) else None
    return float(value) if isinstance(value, (int, float)) else None


def _range(comment: str, ctype: str, *, where: str, file: str, line: int) -> tuple[Value, Value] | None:
    match = _RANGE.search(comment)
    if match is None or ctype == "bool":
        return None
    try:
        lo, hi = (int(g) if ctype == "int" else float(g) for g in match.groups())
    except ValueError:
        raise ChartError(
            f"{where}: range {match.group(0)} is not a pair of {ctype} values", file=file, line=line
        ) from None
    if lo > hi:
        raise ChartError(f"{where}: empty range {match.group(0)} (lo > hi)", file=file, line=line)
    return lo, hi


def _untyped(node: ast.stmt) -> ast.AnnAssign | None:
    """``name = literal`` as the equivalent declaration (type from the literal), for plain sismic charts."""
    if not (
        isinstance(node, ast.Assign) and len(node.targets) == 1 and isinstance(node.targets[0], ast.Name)
    ):
        return None
    try:
        value = _literal(node.value)
    except ValueError:
        return None
    annotation = ast.Name(id=type(value).__name__, ctx=ast.Load())
    return ast.AnnAssign(
        target=node.targets[0],
        annotation=annotation,
        value=node.value,
        simple=1,
        lineno=node.lineno,
        col_offset=node.col_offset,
    )


def parse_preamble(
    text: str | None, *, file: str, line: int, findings: list[Finding] | None = None
) -> dict[str, Declaration]:
    """Parse a preamble into declarations, in order.

    Untyped ``name = literal`` assignments are declarations of the literal's type. Any other statement
    is refused; with ``findings`` (``hillclimb check``/``render`` on any sismic chart) it is appended
    there as an error instead of raised, and skipped (names it defines are then reported as undeclared
    by the code checks).

    :param text: the preamble code (``None`` or empty: no declarations).
    :param file: the YAML file, for messages and :attr:`Declaration.file`.
    :param line: the YAML line of the preamble's first code line (preamble line 1).
    :raises ChartError: naming the YAML line, for anything but ``NAME: type = literal``.
    """
    if not text or not text.strip():
        return {}
    try:
        tree = ast.parse(text)
    except SyntaxError as exc:
        raise ChartError(
            f"preamble: invalid Python: {exc.msg}", file=file, line=line + (exc.lineno or 1) - 1
        ) from None
    comments = _comments(text)
    decls: dict[str, Declaration] = {}
    for node in tree.body:
        at = line + node.lineno - 1
        if not isinstance(node, ast.AnnAssign):
            node = _untyped(node) or node
        if not (
            isinstance(node, ast.AnnAssign) and isinstance(node.target, ast.Name) and node.value is not None
        ):
            message = (
                "only declarations 'NAME: int|float|bool = literal' or 'name = literal' are allowed, "
                f"found {ast.unparse(node).splitlines()[0]!r} (C has no lists, strings or objects)"
            )
            if findings is None:
                raise ChartError(f"preamble: {message}", file=file, line=at)
            findings.append(Finding("preamble", "error", "preamble", file, at, message))
            continue
        name = node.target.id
        where = f"preamble: declaration of {name}"
        if not (isinstance(node.annotation, ast.Name) and node.annotation.id in _TYPES):
            raise ChartError(
                f"{where}: type must be int, float or bool, not {ast.unparse(node.annotation)!r}",
                file=file,
                line=at,
            )
        ctype: ChartType = node.annotation.id  # type: ignore[assignment]
        try:
            raw = _literal(node.value)
        except ValueError:
            raise ChartError(
                f"{where}: value must be a literal, not {ast.unparse(node.value)!r}", file=file, line=at
            ) from None
        value = _coerce(raw, ctype)
        if value is None:
            raise ChartError(f"{where}: {raw!r} is not a {ctype}", file=file, line=at)
        if ctype == "int" and not INT64_RANGE[0] <= value <= INT64_RANGE[1]:
            raise ChartError(f"{where}: {raw} does not fit in a 64-bit int (the C type int64_t)",
                             file=file, line=at)
        if name in decls:
            raise ChartError(
                f"{where}: {name} is declared twice (first at line {decls[name].line})", file=file, line=at
            )
        comment = comments.get(node.lineno, "")
        bounds = _range(comment, ctype, where=where, file=file, line=at)
        if bounds is not None and not bounds[0] <= value <= bounds[1]:
            raise ChartError(
                f"{where}: default {value!r} is outside its range [{bounds[0]}, {bounds[1]}]",
                file=file,
                line=at,
            )
        decls[name] = Declaration(
            name=name,
            type=ctype,
            default=value,
            value=value,
            kind="parameter" if name.isupper() else "variable",
            range=bounds,
            comment=comment,
            line=at,
            file=file,
        )
    return decls


def merge_declarations(into: dict[str, Declaration], more: Mapping[str, Declaration]) -> None:
    """Merge an included chart's declarations (convention 5): same name needs the same type and default."""
    for name, decl in more.items():
        have = into.get(name)
        if have is None:
            into[name] = decl
        elif (have.type, have.default) != (decl.type, decl.default):
            raise ChartError(
                f"preamble: {name} is declared as {decl.type} = {decl.default!r} here but as "
                f"{have.type} = {have.default!r} in {have.file}:{have.line}",
                file=decl.file,
                line=decl.line,
            )


def _parse_value(text: str, ctype: str) -> Value:
    text = text.strip()
    if ctype == "bool":
        lowered = text.lower()
        if lowered in ("true", "1"):
            return True
        if lowered in ("false", "0"):
            return False
        raise ValueError
    if ctype == "int":
        number = int(text)
        if not INT64_RANGE[0] <= number <= INT64_RANGE[1]:  # the C type is int64_t
            raise ValueError
        return number
    value = float(text)
    if math.isnan(value):  # no C literal, and every comparison with it is false
        raise ValueError
    return value


def apply_params(decls: dict[str, Declaration], params: Mapping[str, str], *, file: str) -> None:
    """Override parameter values from ``NAME=VALUE`` strings (``--param``), in place.

    :raises ParameterError: unknown name, a variable, a value not of the declared type, or outside the range.
    """
    known = [d for d in decls.values() if d.kind == "parameter"]
    listing = ", ".join(f"{d.name}: {d.type}" for d in known) or "(none)"
    for name, text in params.items():
        decl = decls.get(name)
        if decl is None or decl.kind != "parameter":
            what = (
                "is a variable, not a parameter" if decl is not None else "is not a parameter of this chart"
            )
            raise ParameterError(f"{name} {what}; known parameters: {listing}", file=file, field=name)
        expected = {"bool": "bool (true/false/1/0)"}.get(decl.type, decl.type)
        try:
            value = _parse_value(str(text), decl.type)
        except ValueError:
            raise ParameterError(
                f"{name}={text!r}: expected {expected}; known parameters: {listing}", file=file, field=name
            ) from None
        if decl.range is not None and not decl.range[0] <= value <= decl.range[1]:
            raise ParameterError(
                f"{name}={text!r}: outside the declared range [{decl.range[0]}, {decl.range[1]}]",
                file=file,
                field=name,
            )
        decls[name] = replace(decl, value=value)


def parse_param_assignments(items: list[str] | tuple[str, ...]) -> dict[str, str]:
    """``["NAME=VALUE", ...]`` (CLI ``--param``) → ``{NAME: VALUE}``.

    :raises ParameterError: for an item without ``=``.
    """
    out: dict[str, str] = {}
    for item in items:
        name, sep, value = item.partition("=")
        if not sep or not name.strip():
            raise ParameterError(f"expected NAME=VALUE, got {item!r}", field="--param")
        if not item.isascii():  # int("８０") is 80 in Python: refuse rather than store fullwidth digits
            raise ParameterError(
                f"{item!r}: only ASCII is accepted (digits 0-9, '.', '-', 'e')", field="--param"
            )
        out[name.strip()] = value.strip()
    return out


def preamble_source(decls: Mapping[str, Declaration], *, uses_math: bool = False) -> str:
    """The preamble sismic runs: one plain assignment per declaration with the value in force.

    Plain ``NAME = value  # type`` rather than annotated assignments, so that sismic's context holds
    exactly the declared names (an annotated assignment would also put ``__annotations__`` there).
    """
    lines = ["import math"] if uses_math else []
    lines += [f"{d.name} = {d.value!r}  # {d.type}" for d in decls.values()]
    return "\n".join(lines)
