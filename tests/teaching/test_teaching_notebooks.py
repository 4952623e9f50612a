"""Execute every notebook in examples/ top to bottom (a failing cell fails the test)."""

import glob
import os

import time

import nbclient  # the 'test' extra: nbclient, nbformat, ipykernel
import nbformat
import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
EXAMPLES = os.path.join(ROOT, "examples")
NOTEBOOKS = sorted(glob.glob(os.path.join(EXAMPLES, "*.ipynb")))
CELL_TIMEOUT = 90  # seconds per cell (nbclient kills the cell and fails the test)
NOTEBOOK_TIMEOUT = 180  # seconds per notebook; each lesson takes ~10 s here


@pytest.fixture(scope="module")
def kernel_env(tmp_path_factory):
    """A ``python3`` kernelspec that runs *this* interpreter (so a fresh virtual
    environment executes the notebooks with its own packages, whatever other
    python3 kernels are installed), found first through JUPYTER_PATH, and the
    repository on the kernel's PYTHONPATH."""
    import ipykernel  # noqa: F401  (the kernel must be installed in this environment)
    import json
    import sys

    root = tmp_path_factory.mktemp("jupyter")
    spec = root / "kernels" / "python3"
    spec.mkdir(parents=True)
    (spec / "kernel.json").write_text(json.dumps({
        "argv": [sys.executable, "-m", "ipykernel_launcher", "-f", "{connection_file}"],
        "display_name": "Python 3 (lineargraph tests)", "language": "python"}))
    saved = {k: os.environ.get(k) for k in ("JUPYTER_PATH", "PYTHONPATH", "MPLBACKEND")}
    os.environ["JUPYTER_PATH"] = os.pathsep.join(filter(None, [str(root), saved["JUPYTER_PATH"]]))
    os.environ["PYTHONPATH"] = os.pathsep.join(filter(None, [ROOT, saved["PYTHONPATH"]]))
    os.environ.pop("MPLBACKEND", None)  # the notebooks choose the inline backend
    yield "python3"
    for k, v in saved.items():
        if v is None:
            os.environ.pop(k, None)
        else:
            os.environ[k] = v


def test_there_are_notebooks():
    names = {os.path.basename(p) for p in NOTEBOOKS}
    assert {"01_rlc_circuit.ipynb", "02_mechanics.ipynb", "03_fluid_thermal.ipynb",
            "04_dc_motor_rack_pinion.ipynb"} <= names


@pytest.mark.parametrize("path", NOTEBOOKS, ids=os.path.basename)
def test_notebook_is_stored_without_outputs(path):
    nb = nbformat.read(path, as_version=4)
    assert nb.nbformat == 4
    for cell in nb.cells:
        if cell.cell_type == "code":
            assert cell.outputs == [] and cell.execution_count is None, \
                f"{os.path.basename(path)}: stored with outputs"


@pytest.mark.parametrize("path", NOTEBOOKS, ids=os.path.basename)
def test_notebook_runs(path, kernel_env):
    nb = nbformat.read(path, as_version=4)
    client = nbclient.NotebookClient(
        nb, timeout=CELL_TIMEOUT, kernel_name=kernel_env,
        resources={"metadata": {"path": EXAMPLES}}, allow_errors=False)
    start = time.monotonic()
    client.execute()  # raises CellExecutionError naming the failing cell
    elapsed = time.monotonic() - start
    assert elapsed < NOTEBOOK_TIMEOUT, f"{os.path.basename(path)} took {elapsed:.0f} s"
    errors = [o for c in nb.cells if c.cell_type == "code" for o in c.outputs
              if o.output_type == "error"]
    assert not errors
