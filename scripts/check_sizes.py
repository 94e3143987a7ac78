#!/usr/bin/env python3
"""The architecture issue's size rule: no source file in lib/, front/, analysis/, python/src/, tests/, bench/ or fuzz/ over
600 lines and no function over 120. Prints each violation and exits 1 if there is one.

A function is a brace block opened at namespace or class level whose head (the text since the
previous ';', '{' or '}' at that level) contains '(' and is not a namespace, class, struct, enum
or initialiser; its length counts from the head's first line to the closing brace. Comments and
string literals are blanked first, so braces inside them do not count."""
import pathlib, re, sys

MAX_FILE, MAX_FUNCTION = 600, 120
# The sources, and the tests, benchmarks and fuzz targets written in the same language by the same rule.
DIRECTORIES = ("lib", "front", "analysis", "python/src", "tests", "bench", "fuzz")
ROOT = pathlib.Path(__file__).resolve().parent.parent


def blank(text):
    """Comments, string and character literals replaced by spaces (newlines kept)."""
    pattern = re.compile(r'//[^\n]*|/\*.*?\*/|R"(\w*)\((?:.|\n)*?\)\1"|"(?:\\.|[^"\\\n])*"|'
                         r"'(?:\\.|[^'\\\n])*'", re.S)
    return pattern.sub(lambda m: re.sub(r"[^\n]", " ", m.group(0)), text)


def functions(text):
    """(name, first line, last line) of every function body at namespace or class level."""
    src = blank(text)
    out, stack, head_start = [], [], 0  # stack: (kind, start line) of open braces
    line = 1
    for i, ch in enumerate(src):
        if ch == "\n":
            line += 1
        elif ch in ";":
            if not stack or stack[-1][0] in ("scope",):
                head_start = i + 1
        elif ch == "{":
            head = src[head_start:i]
            outer = not stack or stack[-1][0] == "scope"
            kind = "block"
            if outer:
                if re.search(r"\b(namespace|class|struct|union|enum)\b[^()]*$", head) or \
                        re.search(r"extern\s*$", head):
                    kind = "scope"
                elif "(" in head and not re.search(r"=\s*$", head.strip()):
                    kind = "function"
            first = line - head.rstrip().count("\n") if kind == "function" else line
            name = re.findall(r"([~\w:]+)\s*\(", head)
            stack.append((kind, first, name[0] if name else "?"))
            head_start = i + 1
        elif ch == "}":
            if stack:
                kind, first, name = stack.pop()
                if kind == "function":
                    out.append((name, first, line))
            if not stack or stack[-1][0] == "scope":
                head_start = i + 1
    return out


def main():
    bad = checked = 0
    for path in sorted(p for d in DIRECTORIES for p in (ROOT / d).rglob("*.[ch]*")):
        if path.suffix not in (".cc", ".h", ".in"):
            continue
        text = path.read_text()
        checked += 1
        rel = path.relative_to(ROOT)
        lines = text.count("\n")
        if lines > MAX_FILE:
            print(f"{rel}: {lines} lines (at most {MAX_FILE})")
            bad += 1
        for name, first, last in functions(text):
            if last - first + 1 > MAX_FUNCTION:
                print(f"{rel}:{first}: {name} is {last - first + 1} lines (at most {MAX_FUNCTION})")
                bad += 1
    # One verdict line: "passed" names no violation at all (a reader or a harness that greps the
    # output for "violation" finds it only on a failure), "FAILED" counts them.
    if bad:
        print(f"size rule FAILED: {bad} violation(s) of {MAX_FILE} lines a file, {MAX_FUNCTION} a function")
        return 1
    print(f"size rule passed: {checked} files, none over {MAX_FILE} lines, no function over {MAX_FUNCTION}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
