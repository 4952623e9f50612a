"""The distribution: what the wheel holds, and the README's commands run
from it outside the checkout (models by name, no ``models/`` folder)."""

import os
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest
import tomllib

import lineargraph as lg

ROOT = Path(__file__).resolve().parents[2]


def test_pyproject_lists_every_package_and_reads_the_one_version():
    meta = tomllib.loads((ROOT / "pyproject.toml").read_text())
    listed = set(meta["tool"]["setuptools"]["packages"])
    on_disk = {"lineargraph"} | {
        "lineargraph." + p.name for p in (ROOT / "lineargraph").iterdir()
        if (p / "__init__.py").is_file()} | {"lineargraph.models"}
    assert listed == on_disk
    assert meta["tool"]["setuptools"]["package-dir"] == {"lineargraph.models": "models"}
    assert meta["project"]["license"] == "MIT"          # SPDX expression, not a table
    assert meta["project"]["license-files"] == ["LICENSE"]
    assert "version" in meta["project"]["dynamic"]
    assert meta["tool"]["setuptools"]["dynamic"]["version"] == {"attr": "lineargraph.__version__"}


@pytest.fixture(scope="module")
def installed_wheel(tmp_path_factory):
    """The package built as a wheel and installed into a folder of its own."""
    tmp = tmp_path_factory.mktemp("wheel")
    build = subprocess.run([sys.executable, "-m", "pip", "wheel", "--no-deps", "-q", "-w",
                            str(tmp / "dist"), str(ROOT)], capture_output=True, text=True, check=False)
    assert build.returncode == 0, build.stderr
    (wheel,) = (tmp / "dist").glob("lineargraph-*.whl")
    site = tmp / "site"
    inst = subprocess.run([sys.executable, "-m", "pip", "install", "--no-deps", "-q",
                           "--target", str(site), str(wheel)], capture_output=True, text=True, check=False)
    assert inst.returncode == 0, inst.stderr
    return wheel, site


def test_the_wheel_holds_the_models_the_licence_and_the_type_marker(installed_wheel):
    wheel, _ = installed_wheel
    assert wheel.name == f"lineargraph-{lg.__version__}-py3-none-any.whl"
    names = set(zipfile.ZipFile(wheel).namelist())
    for model in lg.builtin_models():
        assert f"lineargraph/models/{model}.py" in names
    assert "lineargraph/py.typed" in names
    assert f"lineargraph-{lg.__version__}.dist-info/licenses/LICENSE" in names
    metadata = zipfile.ZipFile(wheel).read(
        f"lineargraph-{lg.__version__}.dist-info/METADATA").decode()
    assert "License-Expression: MIT" in metadata


def test_the_readme_commands_run_from_the_wheel_outside_the_checkout(installed_wheel, tmp_path):
    _, site = installed_wheel
    env = dict(os.environ, PYTHONPATH=str(site), MPLBACKEND="Agg")
    script = str(site / "bin" / "lineargraph")

    def run(*args):
        out = subprocess.run([sys.executable, script, *args], cwd=tmp_path, env=env,
                             capture_output=True, text=True, timeout=300, check=False)
        assert out.returncode == 0, out.stderr
        return out.stdout

    where = subprocess.run([sys.executable, "-c", "import lineargraph; print(lineargraph.__file__)"],
                           cwd=tmp_path, env=env, capture_output=True, text=True, check=True)
    assert where.stdout.strip().startswith(str(site))
    assert run("--version").strip() == f"lineargraph {lg.__version__}"
    listing = run("models")
    assert [line.split()[0] for line in listing.splitlines()] == list(lg.builtin_models())
    text = run("equations", "eversion_robot")
    assert "State model of" in text and "dU_m_ge/dt" in text
    run("simulate", "eversion_robot", "--plot", "eversion.png")
    assert (tmp_path / "eversion.png").stat().st_size > 10_000
    run("equations", "eversion_velocity_control", "--format", "json")
    run("draw", "gear_train", "--out", "gear.png")
    run("check", "heated_room")
    for name in lg.builtin_models():  # every built-in model by name, from the wheel
        assert "State model of" in run("equations", name)
    analysis = run("analyze", "rlc_series", "--format", "json")
    assert '"modes"' in analysis
