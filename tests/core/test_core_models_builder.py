"""The drive-train builder ``lineargraph.core.generators.dc_motor_drive``,
and the model files that use it.

The model files build exactly the systems they built before they shared
the builder:
same elements in the same order, nodes, parameter symbols and values, and
the same derived state models, for every parameter set.

The reference, ``tests/data/models_before_builder.json``, is written by
this module from the model files as they were before the builder (commit
8eb13fd), run with today's code, so that it records today's element data
(the piston kind and its area, the friction kind and its friction data)::

    mkdir /tmp/before
    for f in dc_motor_rack_pinion eversion_robot eversion_velocity_control; do
        git show 8eb13fd:models/$f.py > /tmp/before/$f.py; done
    python tests/core/test_core_models_builder.py /tmp/before

(The first reference, taken before piston and friction were element
kinds, had the growing element's ``Fc`` as a ``through_source`` and the
piston as a ``gyrator``; regenerated as above it differs from it in those
two kind names and the added element data only: the same derived state
models, printed identically.)  The chapter-3 file has since asked for the
thesis' tree (``keep_in_tree = ["m"]``, state ``U_m`` as in eq. 3.87, issue
11): its two entries record that request and the state model it gives; their
elements, nodes, values and friction data are those of the first reference.
State equations are compared symbolically,
so that a different (equal) printed form of an expression is not a change.
"""

import importlib.util
import json
import os
import sys

import pytest
import sympy as sp

import lineargraph as lg
from lineargraph.cli import model_json

HERE = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))  # tests/
MODELS = os.path.join(os.path.dirname(HERE), "models")
REFERENCE = os.path.join(HERE, "data", "models_before_builder.json")

SETS = {
    "dc_motor_rack_pinion.py": ["thesis", "corrected"],
    "eversion_robot.py": ["thesis", "corrected"],
    "eversion_velocity_control.py": ["thesis", "corrected", "feasible"],
}


def _module(file, models=MODELS):
    path = os.path.join(models, file)
    spec = importlib.util.spec_from_file_location("models_" + file[:-3], path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def _model(model):
    d = model_json(model)
    d.pop("name")
    return d


def _friction(system):
    """Each friction element's data, with its Coulomb level resolved."""
    return {name: [spec.coulomb, spec.static, spec.viscous, spec.stribeck_velocity, spec.smooth]
            for name, spec in sorted(lg.friction.elements(system).items())}


def describe(file, parameter_set, models=MODELS):
    """Everything a model file's ``build(parameter_set)`` determines, as JSON data."""
    system = lg.load_model(os.path.join(models, file), parameter_set)
    out = {
        "name": system.name,
        "elements": [[e.name, e.kind.name, list(e.branches), str(e.param), str(e.value),
                      str(e.area)] for e in system.elements.values()],
        "branches": {b: [str(system.branch(b)[0]), str(system.branch(b)[1]),
                         system.branch(b)[2]["domain"]] for b in system.branches},
        "values": {k: (v if isinstance(v, float) else str(v)) for k, v in system.values.items()},
        "keep_in_tree": list(system.keep_in_tree),
        "friction": _friction(system),
        "model": _model(system.state_model()),
    }
    if file == "eversion_velocity_control.py":
        mod = _module(file, models)
        out["thesis_loop"] = _model(mod.thesis_loop(parameter_set).state_model())
        out["pi_loop"] = _model(mod.pi_loop(parameter_set).state_model())
    return out


def _reference():
    with open(REFERENCE) as fh:
        return json.load(fh)


CASES = [(f, p) for f, sets in SETS.items() for p in sets]


def test_every_parameter_set_is_covered():
    for file, sets in SETS.items():
        assert list(_module(file).PARAMETER_SETS) == sets
    assert sorted(_reference()) == sorted(f"{f}:{p}" for f, p in CASES)


def _same_model(now, before, where):
    for key in before:
        if key in ("rhs", "A", "B"):
            continue
        if key == "counts":  # the counts recorded then (fields added since: n_tracked)
            assert {k: now[key][k] for k in before[key]} == before[key], f"{where}: {key}"
            assert now[key].get("n_tracked", 0) == 0, where
            continue
        assert now[key] == before[key], f"{where}: {key}"
    assert sorted(now["rhs"]) == sorted(before["rhs"]), f"{where}: states"  # order: "states"
    for x, f in before["rhs"].items():
        assert sp.expand(sp.sympify(now["rhs"][x]) - sp.sympify(f)) == 0, f"{where}: d{x}/dt"
    for key in ("A", "B"):
        if before[key] is None:
            assert now[key] is None, where
            continue
        diff = sp.Matrix(now[key]).applyfunc(sp.sympify) - sp.Matrix(before[key]).applyfunc(sp.sympify)
        assert diff.applyfunc(sp.expand) == sp.zeros(*diff.shape), f"{where}: {key}"


@pytest.mark.parametrize("file, parameter_set", CASES)
def test_model_file_builds_what_it_built_before(file, parameter_set):
    before = _reference()[f"{file}:{parameter_set}"]
    now = describe(file, parameter_set)
    for key in ("name", "elements", "branches", "values", "keep_in_tree", "friction"):
        assert now[key] == before[key], key
    for key in ("model", "thesis_loop", "pi_loop"):
        if key in before:
            _same_model(now[key], before[key], f"{file}:{parameter_set} {key}")


def test_drive_with_a_rack_mass_has_the_reflected_inertia():
    """Hand derivation: the rack sees m + (J2 + n^2 J1)/rho^2 and the force
    n*Kt*i/rho; the motor's back-EMF is Kt*n*U/rho."""
    s = lg.generators.dc_motor_drive(lg.System("drive"), rack="v")
    s.mass("m", "v")
    model = s.state_model(keep_in_tree=["m"])
    Vs, R, L, Kt, n, rho, J1, J2, B1, B2, m, i, U = sp.symbols(
        "Vs R L Kt n rho J1 J2 B1 B2 m i_L U_m")
    assert model.states == (i, U)
    expected = ((Vs - R * i - Kt * n * U / rho) / L,
                (Kt * n * rho * i - (B1 * n ** 2 + B2) * U) / (rho ** 2 * m + n ** 2 * J1 + J2))
    for f, g in zip(model.rhs, expected):
        assert sp.simplify(f - g) == 0
    assert {p.name for p in model.parameters} == {"R", "L", "Kt", "n", "rho", "J1", "J2", "B1",
                                                  "B2", "m"}


def test_drive_declares_its_elements_in_order_on_the_given_rack_node():
    s = lg.generators.dc_motor_drive(lg.System("drive"), rack="v_ac", damper_first=True)
    assert list(s.elements) == ["Vs", "R", "L", "motor", "B1", "J1", "gear", "J2", "B2", "rack"]
    assert s.branch("rack_1")[:2] == ("v_ac", "gnd_t")
    assert str(s.elements["gear"].param) == "n" and str(s.elements["rack"].param) == "rho"


def test_drive_refuses_a_bad_damper_first():
    with pytest.raises(lg.ParameterError, match="dc_motor_drive: damper_first must be True or "
                                                "False, got 'yes'"):
        lg.generators.dc_motor_drive(lg.System("drive"), damper_first="yes")


def test_drive_refuses_a_rack_node_of_another_domain():
    s = lg.System("drive")
    s.capacitor("C", "v")  # 'v' is now an electrical node
    with pytest.raises(lg.TopologyError, match="'rack'"):
        lg.generators.dc_motor_drive(s, rack="v")


if __name__ == "__main__":
    if len(sys.argv) != 2 or os.path.samefile(sys.argv[1], MODELS):
        sys.exit("usage: python tests/test_models_builder.py DIR, DIR holding the model files "
                 "as they were before the builder (see the module docstring)")
    data = {f"{f}:{p}": describe(f, p, sys.argv[1]) for f, p in CASES}
    with open(REFERENCE, "w") as fh:
        json.dump(data, fh, indent=1, sort_keys=True)
        fh.write("\n")
    print(f"wrote {REFERENCE}", file=sys.stderr)
