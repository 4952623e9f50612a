"""Shared test configuration."""

import importlib.util
import os
import sys

import pytest

# the tests need the package's dependencies and its 'test' extra: say how to get them
# instead of a traceback from the first import that fails
_MISSING = [m for m in ("sympy", "numpy", "scipy", "networkx", "matplotlib", "hypothesis")
            if importlib.util.find_spec(m) is None]
if _MISSING:
    raise pytest.UsageError(
        f"the tests need {', '.join(_MISSING)}, not installed for {sys.executable}: "
        "install them with  python -m pip install -e '.[test]'  (the README's second command)")

import matplotlib  # noqa: E402

matplotlib.use("Agg")

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
MODELS = os.path.join(ROOT, "models")
EXAMPLES = os.path.join(ROOT, "examples")
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

# the persistent cache of derived models (lineargraph.numeric.cache) is off in
# the tests, so that every test derives what it checks and nothing is written
# to the user's cache directory; the cache tests turn it on in a temporary
# directory (the fixture ``on`` below)
os.environ["LINEARGRAPH_CACHE"] = "0"


@pytest.fixture
def on(monkeypatch, tmp_path):
    """The persistent cache on, in a directory of this test's own (returned)."""
    monkeypatch.setenv("LINEARGRAPH_CACHE", "1")
    monkeypatch.setenv("LINEARGRAPH_CACHE_DIR", str(tmp_path / "lgcache"))
    return tmp_path / "lgcache"
