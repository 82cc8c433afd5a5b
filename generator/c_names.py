"""C spellings of chart names: identifiers, string literals and comments in the generated core.

Every user string that reaches generated C goes through one of these three functions (issue 12 item 2:
a state named ``c1 */ int injected(void); ... /*`` must stay text). Each output is plain printable ASCII
without newlines, so no name can end a comment, splice a line (backslash-newline, ``??/`` trigraph of
``-std=c99 -pedantic``), or carry NUL, bidirectional overrides or other control characters.
The generator writes no ``#line`` directives (the YAML position is a comment), so there is no fourth
emission point.
"""

from __future__ import annotations

import hashlib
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


#: longest identifier written (C99 5.2.4.1 guarantees 63 significant initial characters); a longer
#: name is cut and suffixed with a hash of the whole name so two long names stay distinct.
MAX_IDENTIFIER = 63
#: longest text of one comment; a longer one is cut (the YAML position in the comment finds the rest).
MAX_COMMENT = 200


def identifier(name: str, taken: set[str], *, prefix: str = "") -> str:
    """A valid C identifier for ``name``, unique within ``taken`` (which it joins).

    Characters outside ``[0-9A-Za-z_]`` become ``_``; a clash gets ``_2``, ``_3``, ...; at most
    :data:`MAX_IDENTIFIER` characters (plus a clash suffix).
    """
    base = prefix + (re.sub(r"_+", "_", re.sub(r"[^0-9A-Za-z_]", "_", name)).strip("_") or "x")
    if len(base) > MAX_IDENTIFIER - 4:
        digest = hashlib.sha1(name.encode("utf-8", "surrogatepass")).hexdigest()[:8]
        base = f"{base[: MAX_IDENTIFIER - 13]}_{digest}"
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
    for byte in text.encode("utf-8", "backslashreplace"):
        ch = chr(byte)
        if ch in '"\\?':
            out.append("\\" + ch)
        elif 32 <= byte < 127:
            out.append(ch)
        else:
            out.append(f"\\{byte:03o}")
    return '"' + "".join(out) + '"'


def comment(text: str) -> str:
    """``text`` safe inside a one-line ``/* */`` comment: printable ASCII only (a newline or tab
    becomes a space, other characters ``<U+XXXX>``), no ``*/`` or ``/*``, no ``??`` (trigraphs), no
    trailing backslash, at most :data:`MAX_COMMENT` characters."""
    out = []
    for ch in text:
        if ch in "\t\n\r\v\f":
            out.append(" ")
        elif 32 <= ord(ch) < 127:
            out.append(ch)
        else:
            out.append(f"<U+{ord(ch):04X}>")
    safe = "".join(out)
    if len(safe) > MAX_COMMENT:
        safe = safe[: MAX_COMMENT - 3] + "..."
    while True:  # to a fixed point: one replacement can never create another, but be sure
        fixed = safe.replace("*/", "* /").replace("/*", "/ *").replace("??", "? ?")
        if fixed == safe:
            break
        safe = fixed
    return safe.rstrip("\\")
