"""C spellings of chart names: identifiers, string literals and comments in the generated core."""

from __future__ import annotations

import re

#: names that would clash with C keywords or with macros of the headers the core includes.
RESERVED = frozenset(
    (  # noqa: SIM905 - one word per C name reads better as text
        "auto break case char const continue default do double else enum extern float for goto if inline "
        "int long register restrict return short signed sizeof static struct switch typedef union unsigned "
        "void volatile while bool true false errno assert NULL EOF offsetof isnan isinf isfinite signbit "
        "fpclassify HUGE_VAL INFINITY NAN c in out v"
    ).split()
)


def identifier(name: str, taken: set[str], *, prefix: str = "") -> str:
    """A valid C identifier for ``name``, unique within ``taken`` (which it joins).

    Characters outside ``[0-9A-Za-z_]`` become ``_``; a clash gets ``_2``, ``_3``, ...
    """
    base = prefix + (re.sub(r"_+", "_", re.sub(r"[^0-9A-Za-z_]", "_", name)).strip("_") or "x")
    if base[0].isdigit():
        base = "n" + base
    elif base in RESERVED:
        base += "_"
    out, k = base, 2
    while out in taken:
        out, k = f"{base}_{k}", k + 1
    taken.add(out)
    return out


def c_string(text: str) -> str:
    """``text`` as a C string literal (UTF-8; quotes, backslashes, ``?`` (trigraphs) and non-ASCII
    escaped)."""
    out = []
    for byte in text.encode("utf-8"):
        ch = chr(byte)
        if ch in '"\\?':
            out.append("\\" + ch)
        elif 32 <= byte < 127:
            out.append(ch)
        else:
            out.append(f"\\{byte:03o}")
    return '"' + "".join(out) + '"'


def comment(text: str) -> str:
    """``text`` safe inside a one-line ``/* */`` comment."""
    return text.replace("*/", "* /").replace("/*", "/ *").replace("\n", " ")
