"""The reference documentation covers the public API (CTest docs.reference_covers_api, after the
`docs` target): every function declared at namespace scope in lib/include/wip/*.h, in namespace
wip or one nested in it but not in a `detail` namespace, is a function of that namespace in
Doxygen's XML index; and every public name of the Python module (its __all__, and every class it
exposes that is defined in the package: the summaries, Record) is an object of the Sphinx
reference (objects.inv) and appears in its HTML. The headers are read here independently of
Doxygen (comments and literals removed, braces and namespaces tracked).

    python3 check_docs.py SOURCE_DIR DOCS_DIR   (PYTHONPATH: the built module)
"""
import html
import os
import re
import sys
import xml.etree.ElementTree as ET

KEYWORDS = {"if", "for", "while", "switch", "return", "sizeof", "decltype", "static_assert",
            "alignof", "noexcept", "operator", "explicit", "defined"}


def strip(text):
    """The header without comments, string and character literals and preprocessor lines."""
    text = re.sub(r"/\*.*?\*/", " ", text, flags=re.S)
    text = re.sub(r'"(?:\\.|[^"\\\n])*"', '""', text)
    text = re.sub(r"(?<![0-9A-Za-z_])'(?:\\.|[^'\\\n])'", "''", text)
    text = re.sub(r"//[^\n]*", " ", text)
    return "\n".join("" if l.lstrip().startswith("#") else l for l in text.split("\n"))


def declared_functions(header):
    """(namespace, name) of each function declared at the scope of a public wip namespace."""
    with open(header, encoding="utf-8") as f:
        text = strip(f.read())
    found = set()
    stack = []  # the open braces: a namespace name, or None for any other block
    statement = ""
    i = 0
    while i < len(text):
        c = text[i]
        if c in "{};":
            head = statement.strip()
            scope = [s for s in stack]
            public = (scope and all(s is not None for s in scope) and scope[0].startswith("wip")
                      and not any("detail" in s.split("::") for s in scope))
            if public:
                found |= {("::".join(scope), n) for n in function_names(head)}
            if c == "{":
                m = re.fullmatch(r"(?:inline\s+)?namespace\s+([\w:]+)", head)
                stack.append(m.group(1) if m else None)
            elif c == "}" and stack:
                stack.pop()
            statement = ""
        else:
            statement += c
        i += 1
    return found


def function_names(statement):
    """The name a declaration at namespace scope declares, where it declares a function."""
    s = re.sub(r"\s+", " ", statement).strip()
    while s.startswith("template"):  # template <...> prefixes, nested angle brackets included
        depth, j = 0, len("template")
        while j < len(s):
            depth += {"<": 1, ">": -1}.get(s[j], 0)
            j += 1
            if depth == 0 and s[j - 1] == ">":
                break
        s = s[j:].strip()
    declares_no_function = r"(using|typedef|struct|class|union|enum|friend|extern \"\"|namespace)\b"
    if not s or re.match(declares_no_function, s):
        return set()
    m = re.search(r"(?<![\w:~])([A-Za-z_]\w*)\s*\(", s)
    if not m or m.group(1) in KEYWORDS or "=" in s[:m.start()] or "operator" in s[:m.end()]:
        return set()
    before = s[:m.start()].strip()
    if not before or before.endswith("::"):  # a macro call, or a qualified (member) definition
        return set()
    return {m.group(1)}


def doxygen_functions(xml_dir):
    root = ET.parse(os.path.join(xml_dir, "index.xml")).getroot()
    found = set()
    for compound in root.iter("compound"):
        if compound.get("kind") == "namespace":
            ns = compound.findtext("name")
            found |= {(ns, m.findtext("name")) for m in compound.iter("member")
                      if m.get("kind") == "function"}
    return found


def python_names():
    import wip
    names = set(wip.__all__)
    names |= {n for n, v in vars(wip).items()
              if not n.startswith("_") and isinstance(v, type)
              and (getattr(v, "__module__", "") or "").split(".")[0] == "wip"}
    return sorted(names)


def sphinx_objects(html_dir):
    from sphinx.util.inventory import InventoryFile
    with open(os.path.join(html_dir, "objects.inv"), "rb") as f:
        inventory = InventoryFile.load(f, "", os.path.join)
    return {name for kind, entries in inventory.items() if kind.startswith("py:")
            for name in entries}


def main(source, docs):
    failures = []
    headers = sorted(os.path.join(source, "lib", "include", "wip", f)
                     for f in os.listdir(os.path.join(source, "lib", "include", "wip"))
                     if f.endswith(".h"))
    declared = set()
    for h in headers:
        declared |= declared_functions(h)
    documented = doxygen_functions(os.path.join(docs, "cpp", "xml"))
    missing = sorted(declared - documented)
    if missing:
        failures.append(f"{len(missing)} C++ functions not in Doxygen's index: "
                        + ", ".join(f"{ns}::{n}" for ns, n in missing))
    print(f"C++: {len(declared)} public functions declared in {len(headers)} headers, "
          f"{len(declared) - len(missing)} documented")

    html_dir = os.path.join(docs, "html")
    objects = sphinx_objects(html_dir)
    with open(os.path.join(html_dir, "python.html"), encoding="utf-8") as f:
        page = html.unescape(f.read())
    names = python_names()
    absent = [n for n in names if f"wip.{n}" not in objects or f'id="wip.{n}"' not in page]
    if absent:
        failures.append(f"{len(absent)} Python names not in the Sphinx reference: "
                        + ", ".join(absent))
    print(f"Python: {len(names)} public names, {len(names) - len(absent)} documented")
    for f in failures:
        print("FAIL:", f)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main(*sys.argv[1:3]))
