"""Doxygen's INPUT_FILTER for lib/include/wip (docs/reference/Doxyfile.in): the headers document
with plain `//` comments (STYLE.md), which Doxygen would skip. This turns them into Doxygen's:
  - the comment block that opens a file becomes that file's description (`/// \\file`);
  - a comment on lines of its own becomes `///`, documenting the declaration that follows it;
  - a comment after code on the same line becomes `///<`, documenting that member.
Line numbers are kept (a line in, a line out). Comments inside string literals are left alone
(a `//` is taken as a comment only outside double quotes).

    python3 doxygen_filter.py HEADER   (writes the filtered header to stdout)
"""
import os
import re
import sys


def comment_start(line):
    """The index of a `//` comment outside string and character literals, or -1."""
    quote = None
    i = 0
    while i < len(line) - 1:
        c = line[i]
        if quote:
            if c == "\\":
                i += 1
            elif c == quote:
                quote = None
        elif c in "\"'":
            # a digit separator (1'000) is not a character literal
            if not (c == "'" and i > 0 and line[i - 1].isalnum() and line[i + 1].isalnum()):
                quote = c
        elif line.startswith("//", i):
            return i
        i += 1
    return -1


def escape(text):
    """A comment's text as Doxygen prose, not markup: outside `code` spans a backslash or @
    (LaTeX's \\label, a TeX control sequence in io.h) is no Doxygen command, and <word> no HTML
    tag; inside them Doxygen takes the text as it is."""
    parts = text.split("`")
    for i in range(0, len(parts), 2):
        part = parts[i].replace("\\", "\\\\").replace("@", "\\@")
        parts[i] = re.sub(r"<(/?[A-Za-z][^<>]*)>", r"\\<\1\\>", part)
    return "`".join(parts)


def filter_lines(lines, path):
    out = []
    opening = True  # still in the comment block that opens the file
    for n, line in enumerate(lines):
        stripped = line.lstrip()
        if opening and not stripped.startswith("//"):
            opening = False
        if stripped.startswith("///") or stripped.startswith("//!"):
            out.append(line)
        elif stripped.startswith("//"):
            indent = line[: len(line) - len(stripped)]
            text = escape(stripped[2:])
            name = os.path.basename(path)
            first = opening and n == 0
            out.append(f"{indent}/// \\file {name}{text}" if first else f"{indent}///{text}")
        else:
            at = comment_start(line)
            if at > 0 and line[:at].strip():
                out.append(line[:at] + "///<" + escape(line[at + 2:]))
            else:
                out.append(line)
    return out


if __name__ == "__main__":
    with open(sys.argv[1], encoding="utf-8") as f:
        sys.stdout.write("".join(filter_lines(f.read().splitlines(keepends=True), sys.argv[1])))
