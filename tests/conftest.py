"""Shared test configuration."""

import os
import sys

import matplotlib

matplotlib.use("Agg")

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
MODELS = os.path.join(ROOT, "models")
EXAMPLES = os.path.join(ROOT, "examples")
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

# the persistent cache of derived models (lineargraph.numeric.cache) is off in
# the tests, so that every test derives what it checks and nothing is written
# to the user's cache directory; tests/sim/test_sim_cache.py turns it on in a
# temporary directory
os.environ["LINEARGRAPH_CACHE"] = "0"
