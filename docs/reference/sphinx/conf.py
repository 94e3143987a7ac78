# Sphinx for the Python API of the wip module (the `docs` target, docs/CMakeLists.txt): autodoc on
# the built module (PYTHONPATH: build/python), the pages make_pages.py writes into the build tree.
# Run with -W: a warning is an error.
import wip

project = "wip"
version = release = wip.__version__
extensions = ["sphinx.ext.autodoc"]
autodoc_member_order = "bysource"
autodoc_typehints = "signature"
html_theme = "nature"
html_title = f"wip {release}"
html_show_sourcelink = False
html_copy_source = False
exclude_patterns = []
