"""The package layout: lazy top-level names, old flat module paths, no
function named like a module."""

import importlib
import pkgutil
import subprocess
import sys
import types
import warnings

import pytest

import lineargraph as lg

SUBPACKAGES = ("core", "numeric", "sim", "analysis", "units", "teaching", "export")


def _run(code):
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    return out.stdout.strip()


HEAVY = "('sympy', 'networkx', 'numpy', 'scipy', 'matplotlib', 'pint', 'lineargraph.core')"


def test_import_lineargraph_and_the_cli_parser_load_nothing_heavy():
    loaded = _run(f"import sys, lineargraph; print(sorted(m for m in {HEAVY} if m in sys.modules))")
    assert loaded == "[]"
    loaded = _run("import sys; from lineargraph.cli import build_parser; build_parser(); "
                  f"print(sorted(m for m in {HEAVY} if m in sys.modules))")
    assert loaded == "[]"
    # the first use of a core name loads the core, and only the core
    loaded = _run("import sys, lineargraph as lg; lg.System; print(sorted(m for m in ('scipy', "
                  "'matplotlib', 'lineargraph.sim', 'lineargraph.analysis', 'lineargraph.teaching')"
                  " if m in sys.modules))")
    assert loaded == "[]"


def test_the_draw_views_of_the_cli_are_the_drawings_views():
    from lineargraph.cli import build_parser
    from lineargraph.teaching.drawing import VIEWS

    draw = build_parser()._subparsers._group_actions[0].choices["draw"]
    (view,) = [a for a in draw._actions if a.dest == "view"]
    assert tuple(view.choices) == VIEWS


def test_lazy_names_resolve_to_their_layer():
    assert lg.simulate.__module__ == "lineargraph.sim.driver"
    assert lg.friction is importlib.import_module("lineargraph.sim.friction")
    assert lg.controllers is importlib.import_module("lineargraph.analysis.controllers")
    assert lg.codegen is importlib.import_module("lineargraph.numeric.codegen")
    assert set(lg.__all__) <= set(dir(lg))
    for name in lg.__all__:
        assert getattr(lg, name) is not None
    with pytest.raises(AttributeError, match="no attribute 'no_such_name'"):
        lg.no_such_name  # noqa: B018


def test_lineargraph_control_is_a_deprecated_alias_of_controllers():
    with pytest.warns(DeprecationWarning, match="lineargraph.analysis.controllers"):
        control = lg.control
    assert control.p is lg.controllers.p


@pytest.mark.parametrize("old, new", [("trace", "lineargraph.teaching.trace"),
                                      ("io", "lineargraph.core.io"),
                                      ("friction", "lineargraph.sim.friction"),
                                      ("check", "lineargraph.units.report")])
def test_old_flat_module_paths_forward_with_a_warning(old, new):
    code = (f"import warnings; warnings.simplefilter('error')\n"
            f"try:\n    import lineargraph.{old}\nexcept DeprecationWarning as e:\n    print(e)")
    assert _run(code) == f"lineargraph.{old} is deprecated; use {new}"
    code = (f"import warnings; warnings.simplefilter('ignore')\nimport importlib\n"
            f"import lineargraph.{old} as m\nn = importlib.import_module('{new}')\n"
            f"print(all(getattr(m, k) is getattr(n, k) for k in n.__all__))")
    assert _run(code) == "True"


def _modules():
    for pkg in SUBPACKAGES:
        mod = importlib.import_module(f"lineargraph.{pkg}")
        yield mod
        for info in pkgutil.iter_modules(mod.__path__):
            yield importlib.import_module(f"lineargraph.{pkg}.{info.name}")


def test_no_public_function_shares_its_name_with_a_module():
    clashes = []
    for pkg in [lg, *[importlib.import_module(f"lineargraph.{p}") for p in SUBPACKAGES]]:
        if not hasattr(pkg, "__path__"):
            continue
        subs = {i.name for i in pkgutil.iter_modules(pkg.__path__)}
        for name in getattr(pkg, "__all__", ()):
            obj = getattr(pkg, name)
            if name in subs and not isinstance(obj, types.ModuleType):
                clashes.append(f"{pkg.__name__}.{name}")
    assert clashes == []


def test_every_module_declares_its_public_names():
    with warnings.catch_warnings():
        warnings.simplefilter("error", DeprecationWarning)
        for mod in _modules():
            assert hasattr(mod, "__all__"), mod.__name__
            for name in mod.__all__:
                assert hasattr(mod, name), f"{mod.__name__}.{name}"
