"""The models that ship with the package, reached by name."""

import os

import pytest
import sympy as sp

import lineargraph as lg
from lineargraph._model_files import models_folder
from helpers import charpoly

TEXTBOOK = ("rlc_series", "mass_spring_damper", "gear_train", "two_tanks", "heated_room")
THESIS = ("dc_motor_rack_pinion", "eversion_robot", "eversion_velocity_control")


def _charpoly(model):
    """The monic characteristic polynomial with the model's numbers."""
    p = charpoly(model)
    values = {sp.Symbol(k): v for k, v in model.numeric_values().items()}
    return sp.Poly(p.as_expr().xreplace(values), *p.gens)


def test_every_model_file_is_listed_with_its_summary():
    models = lg.builtin_models()
    assert set(models) == set(TEXTBOOK) | set(THESIS)
    folder = models_folder()
    assert sorted(f[:-3] for f in os.listdir(folder)
                  if f.endswith(".py") and f != "__init__.py") == sorted(models)
    assert models["dc_motor_rack_pinion"].startswith("Thesis chapter 3")
    for name in TEXTBOOK:
        assert models[name].startswith("Textbook:")


def test_a_name_and_its_path_load_the_same_system():
    by_name = lg.load_model("eversion_robot", parameter_set="corrected")
    by_path = lg.load_model(os.path.join(models_folder(), "eversion_robot.py"),
                            parameter_set="corrected")
    assert by_name.to_dict() == by_path.to_dict()


@pytest.mark.parametrize("name, wn, zeta", [("rlc_series", 100.0, 0.5),
                                            ("mass_spring_damper", 10.0, 0.1)])
def test_second_order_textbook_models(name, wn, zeta):
    model = lg.load_model(name).state_model()
    assert model.order == 2
    s = sp.Symbol("s")
    expected = sp.Poly(s**2 + 2 * zeta * wn * s + wn**2, s)
    got = _charpoly(model)
    assert [float(c) for c in got.all_coeffs()] == pytest.approx(
        [float(c) for c in expected.all_coeffs()], rel=1e-12)


def test_gear_train_reflects_the_input_inertia():
    model = lg.load_model("gear_train").state_model()
    J1, J2, n, B1, B2 = sp.symbols("J1 J2 n B1 B2")
    assert model.order == 1 and [str(x) for x in model.states] == ["Omega_J2"]
    assert sp.simplify(model.A[0, 0] - (-(B1 * n**2 + B2) / (J2 + n**2 * J1))) == 0


def test_tank_and_room_steady_states():
    tanks = lg.load_model("two_tanks").state_model()
    v = tanks.numeric_values()
    A = sp.Matrix(tanks.A).subs(v)
    B = sp.Matrix(tanks.B).subs(v)
    x = -A.inv() * B * sp.Matrix([1e-4])
    assert [float(x[0]), float(x[1])] == pytest.approx([(1e5 + 2e5) * 1e-4, 2e5 * 1e-4])
    room = lg.load_model("heated_room").state_model()
    v = room.numeric_values()
    A, B = sp.Matrix(room.A).subs(v), sp.Matrix(room.B).subs(v)
    u = sp.Matrix([room.input_values[str(i)] for i in room.inputs])
    x = -A.inv() * B * u
    # series resistances Rw + Ro carry the heater's 1 kW to the outside air
    assert [float(x[0]), float(x[1])] == pytest.approx(
        [278.15 + 1000 * (0.05 + 0.01), 278.15 + 1000 * 0.01])


def test_unknown_name_is_refused_with_a_suggestion():
    with pytest.raises(lg.ParseError, match=r"no built-in model of that name; did you mean "
                                            r"'eversion_robot'\?.*rlc_series"):
        lg.load_model("eversion_robo")
    # a path is still a path: a missing .py file is not looked up by name
    with pytest.raises(lg.ParseError, match=r"^no model file 'eversion_robot2\.py'$"):
        lg.load_model("eversion_robot2.py")
