"""Executes a notebook headless (nbclient, as CI does) in a scratch folder.

    run_notebook.py NOTEBOOK [EXECUTED.ipynb]

Fails when the notebook in the repository holds outputs (they are kept
cleared) or when any cell raises. The store it writes goes to the scratch
folder (DCA_NOTEBOOK_DB); the executed copy, with its outputs, to
EXECUTED.ipynb when given.
"""

import os
import sys
import tempfile
import time

import nbformat
from nbclient import NotebookClient


def main(path, executed=None):
    nb = nbformat.read(path, as_version=4)
    stale = [i for i, c in enumerate(nb.cells) if c.cell_type == "code"
             and (c.outputs or c.execution_count is not None)]
    if stale:
        print(f"{path}: cells {stale} hold outputs; clear them before "
              f"committing (jupyter nbconvert --clear-output --inplace)")
        return 1
    with tempfile.TemporaryDirectory() as tmp:
        os.environ["DCA_NOTEBOOK_DB"] = os.path.join(tmp, "notebook.db")
        os.environ.setdefault("PYDEVD_DISABLE_FILE_VALIDATION", "1")
        # The kernel starts in the scratch folder: a relative path would not
        # find the module there.
        os.environ["PYTHONPATH"] = os.pathsep.join(
            os.path.abspath(p) for p in
            os.environ.get("PYTHONPATH", "").split(os.pathsep) if p)
        t0 = time.monotonic()
        NotebookClient(nb, timeout=600, kernel_name="python3",
                       resources={"metadata": {"path": tmp}}).execute()
        cells = sum(c.cell_type == "code" for c in nb.cells)
        print(f"{path}: {cells} code cells executed in "
              f"{time.monotonic() - t0:.1f} s")
    if executed:
        nbformat.write(nb, executed)
    return 0


if __name__ == "__main__":
    sys.exit(main(*sys.argv[1:3]))
