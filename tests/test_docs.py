"""The documentation site builds with warnings as errors (a broken reference,
a docstring numpydoc cannot read or a failing notebook or page cell fails
this test), every page the site promises is there, and every public name
has its entry in the API reference."""

import importlib
import os
import re
import subprocess
import sys
import types
from pathlib import Path

import myst_nb  # noqa: F401  (the 'test' extra installs the 'docs' tools)
import pytest
import sphinx  # noqa: F401

ROOT = Path(__file__).resolve().parents[1]
DOCS = ROOT / "docs"

PAGES = ["index", "getting_started", "method", "conventions", "formats", "thesis",
         "architecture", "_generated/cli", "_generated/api/index",
         "_generated/tutorials/index", "howto/index",
         *(f"howto/{p}" for p in ("derive", "subsystems", "nonlinear", "simulate_friction",
                                  "close_loop", "analyse", "sweep", "estimate", "units", "draw",
                                  "export", "fmu", "teach"))]


@pytest.fixture(scope="module")
def site(tmp_path_factory):
    out = tmp_path_factory.mktemp("docs") / "html"
    env = dict(os.environ, MPLBACKEND="Agg")
    run = subprocess.run([sys.executable, "-m", "sphinx", "-W", "--keep-going", "-q", "-b",
                          "html", str(DOCS), str(out)], capture_output=True, text=True,
                         env=env, timeout=1200, check=False)
    assert run.returncode == 0, run.stderr[-6000:]
    return out


def test_every_page_is_built(site):
    for page in PAGES:
        assert (site / f"{page}.html").is_file(), page
    tutorials = sorted(p.stem for p in (site / "_generated" / "tutorials").glob("*.html"))
    assert tutorials == sorted(["index", *(p.stem for p in (ROOT / "examples").glob("*.ipynb"))])


def test_the_notebooks_and_pages_were_executed(site):
    # an executed cell leaves its output in the page (the build fails on an error)
    html = (site / "_generated" / "tutorials" / "01_rlc_circuit.html").read_text()
    assert "cell_output" in html
    assert "State model of" in (site / "getting_started.html").read_text()
    assert "Q_pst_2 = A*U_m" in (site / "conventions.html").read_text()


def test_every_public_name_has_an_entry(site):
    sys.path.insert(0, str(DOCS))
    try:
        import _build_pages
    finally:
        sys.path.remove(str(DOCS))
    ids = set()
    for page in (site / "_generated" / "api").glob("*.html"):
        ids |= set(re.findall(r'id="(lineargraph[\w.]*)"', page.read_text()))
    missing = []
    for modname, _ in _build_pages.MODULES:
        mod = importlib.import_module(modname)
        for name in getattr(mod, "__all__", ()):
            if isinstance(getattr(mod, name), types.ModuleType):
                continue
            if not any(i.endswith("." + name) for i in ids):
                missing.append(f"{modname}.{name}")
    assert not missing


def test_every_element_kind_is_sketched_and_tabled(site):
    import lineargraph as lg

    html = (site / "conventions.html").read_text()
    assert "elements.png" in html and (site / "_images" / "elements.png").is_file()
    for kind in lg.KINDS:
        assert f'<span class="pre">{kind}</span>' in html, kind
