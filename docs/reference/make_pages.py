"""The Sphinx sources of the reference (the `docs` target, docs/CMakeLists.txt), written into the
build tree: index.rst (the README's introduction, links to every page and to the C++ reference),
python.rst (autodoc of the built module: its __all__, and the summary classes it returns), one
page for each `## ` section of README.md, and tutorial.rst (the executed notebook, converted by
nbconvert to HTML: nbsphinx is not in Debian 12, and Sphinx reads no Markdown there, so the README's
sections are converted to HTML by nbconvert's Markdown filter too).

    python3 make_pages.py SOURCE_DIR OUT_DIR EXECUTED_NOTEBOOK   (PYTHONPATH: the built module)
"""
import os
import re
import sys

from nbconvert import HTMLExporter
from nbconvert.filters.markdown_mistune import markdown2html_mistune

import wip


def raw_html(html):
    lines = html.split("\n")
    return ".. raw:: html\n\n" + "".join(f"   {line}\n" if line else "\n" for line in lines)


def title(text, underline="="):
    return f"{text}\n{underline * max(len(text), 3)}\n\n"


def readme_sections(readme):
    """(intro, [(heading, body)]) of README.md, split at its `## ` headings (not inside code)."""
    sections, heading, body, fenced = [], None, [], False
    intro = []
    for line in readme.split("\n"):
        if line.startswith("```"):
            fenced = not fenced
        if not fenced and line.startswith("## "):
            if heading is None:
                intro = body
            else:
                sections.append((heading, "\n".join(body)))
            heading, body = line[3:].strip(), []
        else:
            body.append(line)
    sections.append((heading, "\n".join(body)))
    return "\n".join(l for l in intro if not l.startswith("# ")), sections


def slug(heading):
    return "readme-" + re.sub(r"[^a-z0-9]+", "-", heading.lower()).strip("-")


def python_page():
    extra = sorted(n for n, v in vars(wip).items()
                   if not n.startswith("_") and isinstance(v, type) and n not in wip.__all__
                   and (getattr(v, "__module__", "") or "").split(".")[0] == "wip")
    text = title("Python API") + ".. automodule:: wip\n   :members:\n   :undoc-members:\n\n"
    text += title("What the analyses return", "-")
    for name in extra:
        text += f".. autoclass:: wip.{name}\n   :members:\n   :undoc-members:\n\n"
    return text


def main(source, out, notebook):
    os.makedirs(out, exist_ok=True)
    with open(os.path.join(source, "README.md"), encoding="utf-8") as f:
        intro, sections = readme_sections(f.read())
    pages = []
    for heading, body in sections:
        name = slug(heading)
        with open(os.path.join(out, f"{name}.rst"), "w", encoding="utf-8") as f:
            f.write(title(heading) + raw_html(markdown2html_mistune(body)))
        pages.append(name)
    body, _ = HTMLExporter(template_name="basic").from_filename(notebook)
    with open(os.path.join(out, "tutorial.rst"), "w", encoding="utf-8") as f:
        f.write(title("Tutorial (examples/tutorial.ipynb)") + raw_html(body))
    with open(os.path.join(out, "python.rst"), "w", encoding="utf-8") as f:
        f.write(python_page())
    with open(os.path.join(out, "index.rst"), "w", encoding="utf-8") as f:
        f.write(title(f"wip {wip.__version__}: the wheeled inverted pendulum, analysed")
                + raw_html(markdown2html_mistune(intro))
                + "\nThe C++ library's reference (Doxygen, from the headers' comments): "
                  "`C++ API <../cpp/html/index.html>`_.\n\n"
                + ".. toctree::\n   :maxdepth: 1\n\n   python\n   tutorial\n"
                + "".join(f"   {p}\n" for p in pages)
                + "\n* :ref:`genindex`\n")


if __name__ == "__main__":
    main(*sys.argv[1:4])
