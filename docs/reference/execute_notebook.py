"""The executed tutorial for the docs (docs/CMakeLists.txt): the copy the test
python.tutorial_notebook left (build/python/notebook/tutorial.ipynb) where it is newer than the
notebook and every file of the module it ran, else the notebook executed here by nbconvert, as
that test does; so the test suite executes it once.

    python3 execute_notebook.py NOTEBOOK OUT EXECUTED_COPY MODULE_FILE...
"""
import os
import shutil
import subprocess
import sys

notebook, out, copy, module = sys.argv[1], sys.argv[2], sys.argv[3], sys.argv[4:]
if os.path.exists(copy) and all(os.path.getmtime(copy) >= os.path.getmtime(f)
                                for f in [notebook, *module]):
    shutil.copyfile(copy, out)
    print(f"the tutorial as {copy} ran it")
else:
    subprocess.run([sys.executable, "-m", "nbconvert", "--to", "notebook", "--execute",
                    "--log-level=WARN", "--ExecutePreprocessor.timeout=300",
                    "--output-dir", os.path.dirname(out), "--output", os.path.basename(out),
                    notebook], check=True, cwd=os.path.dirname(notebook))
