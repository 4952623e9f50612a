"""The layout: layer contracts (import-linter, configured in pyproject.toml),
a light core, the command line in one module, no cycle-dodging imports and
no private names shared across modules."""

import ast
import os
import pathlib
import shutil
import subprocess
import sys

import pytest
from importlinter.cli import EXIT_STATUS_SUCCESS, lint_imports

ROOT = pathlib.Path(__file__).resolve().parents[1]
PACKAGE = ROOT / "lineargraph"
PYPROJECT = ROOT / "pyproject.toml"


def _env(path):
    env = dict(os.environ)
    env["PYTHONPATH"] = str(path) + os.pathsep + env.get("PYTHONPATH", "")
    return env


def _loaded_after(code):
    """Top-level names of the heavy packages in ``sys.modules`` after ``code`` runs
    in a fresh interpreter."""
    probe = (f"{code}\nimport sys\n"
             "print(sorted({m.split('.')[0] for m in sys.modules} & {'scipy', 'matplotlib'}))")
    out = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True,
                         env=_env(ROOT), cwd=ROOT, check=True).stdout
    return out.strip().splitlines()[-1]


def test_layer_contracts_are_kept(capsys):
    status = lint_imports(config_filename=str(PYPROJECT), no_cache=True, no_logo=True)
    assert status == EXIT_STATUS_SUCCESS, capsys.readouterr().out


def test_a_broken_layer_is_reported(tmp_path):
    """The contracts do fail: a copy of the package whose core imports the
    simulation driver breaks both (an upward import, and scipy under core)."""
    shutil.copytree(PACKAGE, tmp_path / "lineargraph",
                    ignore=shutil.ignore_patterns("__pycache__"))
    shutil.copy(PYPROJECT, tmp_path / "pyproject.toml")
    domains = tmp_path / "lineargraph" / "core" / "domains.py"
    domains.write_text(domains.read_text() + "\nfrom ..sim import driver  # noqa\n")
    r = subprocess.run([sys.executable, "-c",
                        "import sys\nfrom importlinter.cli import lint_imports\n"
                        "sys.exit(lint_imports('pyproject.toml', no_cache=True, no_logo=True))"],
                       capture_output=True, text=True, cwd=tmp_path,
                       env={**os.environ, "PYTHONPATH": str(tmp_path)})
    assert r.returncode == 1, r.stdout + r.stderr
    assert "Contracts: 0 kept, 2 broken." in r.stdout
    assert "lineargraph.core.domains -> lineargraph.sim.driver" in r.stdout
    assert "lineargraph.core is not allowed to import scipy" in r.stdout


def test_core_imports_neither_scipy_nor_matplotlib():
    assert _loaded_after("import lineargraph.core") == "[]"
    # the test can fail: the simulation layer does load scipy
    assert _loaded_after("import lineargraph.sim") == "['scipy']"


def test_cli_parser_is_light():
    """``lineargraph --help`` builds every subcommand without scipy or matplotlib."""
    code = ("import contextlib, io\nfrom lineargraph.cli import main\n"
            "with contextlib.redirect_stdout(io.StringIO()) as f:\n"
            "    try:\n        main(['--help'])\n    except SystemExit:\n        pass\n"
            "assert 'equations,simulate,draw,check' in f.getvalue()")
    assert _loaded_after(code) == "[]"


def _modules():
    for path in sorted(PACKAGE.rglob("*.py")):
        yield path.relative_to(ROOT).as_posix(), ast.parse(path.read_text())


def test_only_cli_defines_command_line_code():
    found = []
    for name, tree in _modules():
        for node in ast.walk(tree):
            if isinstance(node, ast.FunctionDef) and node.name == "register_cli":
                found.append(f"{name}: def register_cli")
            if isinstance(node, (ast.Import, ast.ImportFrom)):
                mods = [a.name for a in node.names] if isinstance(node, ast.Import) else [node.module]
                if "argparse" in mods and name != "lineargraph/cli.py":
                    found.append(f"{name}: imports argparse")
    assert found == []


#: Packages a function may import lazily: optional extras and heavy libraries
#: kept out of a light import on purpose, and the standard library's difflib.
LAZY_OK = {"pint", "control", "pandas", "dask", "distributed", "tqdm", "numba",
           "matplotlib", "scipy", "numpy", "difflib"}

#: Function-level imports of the package's own modules that remain (none: a
#: module imports what it needs at its top; a view of a higher layer is named by
#: a string in :mod:`lineargraph.core.views`).
KNOWN_DODGES = {}


def _function_imports():
    out = {}
    for name, tree in _modules():
        for fn in ast.walk(tree):
            if not isinstance(fn, (ast.FunctionDef, ast.AsyncFunctionDef)):
                continue
            for node in ast.walk(fn):
                if isinstance(node, ast.Import):
                    mods = [a.name for a in node.names]
                elif isinstance(node, ast.ImportFrom):
                    mods = ["." * node.level + (node.module or "")]
                else:
                    continue
                for m in mods:
                    if m.split(".")[0] not in LAZY_OK:
                        out.setdefault(name, set()).add(m)
    return out


def test_no_function_level_imports_but_lazy_extras():
    # the command builds its parser from argparse alone (``lineargraph --help``
    # loads no sympy): each subcommand imports the layers it uses when it runs
    cli = _function_imports().pop("lineargraph/cli.py")
    assert cli and all(m.startswith((".core.", ".sim.", ".analysis.", ".teaching.", ".units."))
                       for m in cli), cli
    rest = _function_imports()
    rest.pop("lineargraph/cli.py")
    assert rest == KNOWN_DODGES


#: Private names still imported across modules (none: what is shared has a
#: public name in its home module).
KNOWN_PRIVATE = {}


def test_no_private_names_imported_across_modules():
    found = {}
    for name, tree in _modules():
        # modules imported under a name: ``from . import lti_analysis as an``
        modules = {a.asname or a.name for node in ast.walk(tree)
                   if isinstance(node, ast.ImportFrom) and node.level and node.module is None
                   for a in node.names}
        for node in ast.walk(tree):
            if isinstance(node, ast.ImportFrom) and (node.level or
                                                     (node.module or "").startswith("lineargraph")):
                for a in node.names:
                    if a.name.startswith("_") and not a.name.startswith("__") and a.name != "_compat":
                        found.setdefault(name, set()).add(a.name)
            if (isinstance(node, ast.Attribute) and isinstance(node.value, ast.Name)
                    and node.value.id in modules
                    and node.attr.startswith("_") and not node.attr.startswith("__")):
                found.setdefault(name, set()).add(f"{node.value.id}.{node.attr}")
    assert found == KNOWN_PRIVATE


@pytest.mark.parametrize("module", ["lineargraph.sim.driver", "lineargraph.teaching.drawing",
                                    "lineargraph.units.report"])
def test_library_modules_have_no_cli_names(module):
    import importlib

    mod = importlib.import_module(module)
    assert not hasattr(mod, "register_cli")
    assert "register_cli" not in mod.__all__
