"""Nonlinear storage and displacement states (issue 17).

Each system is checked against a result derived by hand or an independent
scipy integration of the equation written out here (not from the
package's derivation):

* Duffing oscillator ``m x'' + c x' + k1 x + k3 x^3 = F0 cos(w t)`` from a
  cubic spring, and the free undamped one conserving
  ``m v^2/2 + k1 x^2/2 + k3 x^4/4``;
* a conical tank (``V = pi alpha^2 h^3/3``) draining through an orifice
  ``Q = Cd a sqrt(2 P/rho)``: Torricelli's ``h(t)^(5/2) = h0^(5/2) - 5 K t/2``
  and its draining time ``2 h0^(5/2)/(5 K)``, ``K = Cd a sqrt(2 g)/(pi alpha^2)``;
* a saturating inductor ``i = I0 sinh(lambda/lambda0)`` driven through a
  resistor, against ``lambda' = Vs - R i(lambda)``;
* energy balance on each trajectory (stored + dissipated = supplied);
* the bad inputs: a non-invertible law where the tree needs its inverse, a
  tracked name that clashes.
"""

import math

import numpy as np
import pytest
import sympy as sp
from helpers import energy_balance_error, stored_energy
from scipy.integrate import solve_ivp

import lineargraph as lg
from lineargraph.analysis.linearization import linearize
from lineargraph.exceptions import ElementError, ModelError, ParseError

t = lg.t


def duffing(F0=0.0, c=0.0):
    s = lg.System("Duffing")
    s.force_source("F", "v", value=f"{F0}*cos(1.3*t)")
    s.mass("m", "v", value=1.5)
    s.nonlinear_spring("k", "v", force="k1*x + k3*x**3", values={"k1": 2.0, "k3": 0.8})
    if c:
        s.damper("c", "v", value=c)
    return s


def test_nonlinear_spring_state_is_its_displacement():
    s = duffing(c=0.3)
    eqs = s.equations()
    # the derived equations say the state is the energy variable, x_k
    assert [str(e) for e in eqs.elemental if e.source == "k"] == [
        "dx_k/dt = U_k", "F_k = k1*x_k + k3*x_k**3"]
    m = s.state_model()
    U, x, F = sp.symbols("U_m x_k F")
    mm, c, k1, k3 = sp.symbols("m c k1 k3")
    assert m.states == (U, x)
    assert sp.simplify(m.rhs[0] - (F - c * U - k1 * x - k3 * x ** 3) / mm) == 0
    assert m.rhs[1] == U
    assert not m.is_linear


def test_duffing_forced_against_an_independent_integration():
    s = duffing(F0=1.2, c=0.3)
    r = lg.simulate(s, 20.0, x0={"U_m": 0.2, "x_k": 0.5}, rtol=1e-10, atol=1e-12,
                    n_points=201)

    def ode(tt, y):  # m x'' + c x' + k1 x + k3 x^3 = F0 cos(w t)
        x, v = y
        return [v, (1.2 * math.cos(1.3 * tt) - 0.3 * v - 2.0 * x - 0.8 * x ** 3) / 1.5]

    ref = solve_ivp(ode, (0, 20.0), [0.5, 0.2], t_eval=r.t, rtol=1e-11, atol=1e-13,
                    method="DOP853")
    x = r.x[:, list(r.states).index("x_k")]
    assert np.max(np.abs(x - ref.y[0])) < 1e-6


def test_duffing_free_undamped_conserves_energy():
    s = duffing()
    m = s.state_model()
    vals = {sp.Symbol(k): v for k, v in s.values.items()}
    err, *_ = energy_balance_error(s, m, vals, {sp.Symbol("F"): sp.Integer(0)}, [0.0, 1.3],
                                  15.0)
    assert err < 1e-8
    # and the stored energy is the hand-written one
    U, x = sp.symbols("U_m x_k")
    W = sum(stored_energy(s, e, m) for e in ("m", "k"))
    hand = sp.Symbol("m") * U ** 2 / 2 + sp.Symbol("k1") * x ** 2 / 2 + sp.Symbol("k3") * x ** 4 / 4
    assert sp.simplify(W - hand) == 0


def test_duffing_forced_energy_balance():
    s = duffing(F0=1.2, c=0.3)
    m = s.state_model()
    vals = {sp.Symbol(k): v for k, v in s.values.items()}
    err, least, *_ = energy_balance_error(s, m, vals, {sp.Symbol("F"): 1.2 * sp.cos(1.3 * t)},
                                      [0.1, 0.4], 12.0)
    assert err < 1e-8 and least >= -1e-12


def test_duffing_linearization_at_an_operating_point():
    # at rest at x0: d2x/dt2 = -(k1 + 3 k3 x0^2)/m (x - x0)
    s = duffing(c=0.3)
    m = s.state_model()
    x0 = 0.7
    lin = linearize(m, states={"U_m": 0.0, "x_k": x0}, inputs={"F": 2.0 * x0 + 0.8 * x0 ** 3},
                    params=dict(s.values))
    A = np.asarray(lin.A.xreplace({sp.Symbol(k): v for k, v in s.values.items()}),
                   dtype=float)
    assert A == pytest.approx(np.array([[-0.3 / 1.5, -(2.0 + 3 * 0.8 * x0 ** 2) / 1.5],
                                        [1.0, 0.0]]), rel=1e-12)


# ------------------------------------------------------------------ a draining conical tank
G, RHO, CD, A0, ALPHA, H0 = 9.81, 1000.0, 0.6, 1e-4, 0.5, 1.2


def conical_tank():
    s = lg.System("conical tank")
    # V = pi alpha^2 h^3 / 3, so h = (3 V / (pi alpha^2))^(1/3) and P = rho g h
    s.nonlinear_tank("tank", "p", pressure="rho*g*(3*V/(pi*alpha**2))**(1/3)",
                     values={"rho": RHO, "g": G, "alpha": ALPHA})
    s.nonlinear("orifice", "p", domain="fluid", through="Cd*a0*sqrt(2*a/rho)",
                values={"Cd": CD, "a0": A0})
    return s


def test_conical_tank_drains_in_the_torricelli_time():
    s = conical_tank()
    m = s.state_model()
    assert m.states == (sp.Symbol("V_tank"),)
    V0 = math.pi * ALPHA ** 2 * H0 ** 3 / 3
    K = CD * A0 * math.sqrt(2 * G) / (math.pi * ALPHA ** 2)
    T_drain = 2 * H0 ** 2.5 / (5 * K)
    ts = np.linspace(0, 0.95 * T_drain, 40)
    r = lg.simulate(s, float(ts[-1]), x0=[V0], t_eval=ts, rtol=1e-11, atol=1e-16)
    V = r.x[:, 0]
    h = (3 * V / (math.pi * ALPHA ** 2)) ** (1 / 3)
    h_exact = (H0 ** 2.5 - 2.5 * K * ts) ** 0.4
    assert np.max(np.abs(h - h_exact)) < 1e-7 * H0
    # the draining time read off every point of the trajectory
    T_read = ts + 2 * h ** 2.5 / (5 * K)
    assert T_read == pytest.approx(T_drain, rel=1e-6)


def test_conical_tank_energy_balance():
    s = conical_tank()
    m = s.state_model()
    vals = {sp.Symbol(k): v for k, v in s.values.items()}
    V0 = math.pi * ALPHA ** 2 * H0 ** 3 / 3
    err, least, *_ = energy_balance_error(s, m, vals, {}, [V0], 200.0)
    assert err < 1e-8 and least >= -1e-12


# ------------------------------------------------------------------ a saturating inductor
I0, LAM0, R, VA, W = 0.05, 0.2, 4.0, 1.5, 3.0


def saturating_inductor():
    s = lg.System("saturating inductor")
    s.voltage_source("Vs", "a", value=f"{VA}*sin({W}*t)")
    s.resistor("R", "a", "b", value=R)
    s.nonlinear_inductor("L", "b", current="I0*sinh(lambda_L/lam0)",
                         values={"I0": I0, "lam0": LAM0})
    return s


def test_saturating_inductor_against_an_independent_integration():
    s = saturating_inductor()
    m = s.state_model(outputs=["i_L"])
    assert m.states == (sp.Symbol("lambda_L"),)
    r = lg.simulate(s, 6.0, t_eval=np.linspace(0, 6, 121), outputs=["i_L"], rtol=1e-10,
                    atol=1e-13)

    def ode(tt, y):  # lambda' = Vs - R i(lambda)
        return [VA * math.sin(W * tt) - R * I0 * math.sinh(y[0] / LAM0)]

    ref = solve_ivp(ode, (0, 6.0), [0.0], t_eval=r.t, rtol=1e-12, atol=1e-14,
                    method="DOP853")
    i_ref = I0 * np.sinh(ref.y[0] / LAM0)
    assert np.max(np.abs(r.y[:, 0] - i_ref)) < 1e-7
    assert np.max(np.abs(i_ref)) > 0.1  # well into saturation (i > 2 I0)


def test_saturating_inductor_energy_balance():
    s = saturating_inductor()
    m = s.state_model()
    vals = {sp.Symbol(k): v for k, v in s.values.items()}
    err, least, *_ = energy_balance_error(s, m, vals, {sp.Symbol("Vs"): VA * sp.sin(W * t)},
                                      [0.0], 6.0)
    assert err < 1e-8 and least >= -1e-12


# ------------------------------------------------------------------ dependent nonlinear storage
def test_dependent_nonlinear_storage_through_its_inverse():
    # two springs in series on a moving node: the second (declared later) is
    # dependent storage, its displacement the inverse of its law at F
    s = lg.System()
    s.velocity_source("Us", "a")
    s.nonlinear_spring("k1", "a", "b", force="c1*sinh(x)")
    s.spring("k2", "b")
    m = s.state_model()
    # the state is the nonlinear spring's x_k1; the linear spring is
    # dependent: dF/dt = k2 U_k2, with U_k2 = Us - U_k1 ... solved exactly
    x, Us = sp.symbols("x_k1 Us")
    c1, k2 = sp.symbols("c1 k2")
    (rhs,) = m.rhs
    # by hand: F = c1 sinh(x) = F_k2, dF/dt = c1 cosh(x) x' = k2 (Us - x')
    assert sp.simplify(rhs - k2 * Us / (k2 + c1 * sp.cosh(x))) == 0


def test_dependent_nonlinear_storage_needs_an_invertible_law():
    s = lg.System()
    s.velocity_source("Us", "a")
    s.spring("k2", "a", "b")
    s.nonlinear_spring("k", "b", force="c*x**2")
    assert s.state_model(keep_in_links=["k"]).states == (sp.Symbol("x_k"),)  # no inverse needed
    # as dependent storage (the earlier-declared k2 is the state): x = +-sqrt(F/c)
    with pytest.raises(ModelError, match=r"nonlinear storage element 'k'.*x_k as a function of "
                                         r"its through variable F_k.*not invertible"):
        s.state_model()


def test_dependent_hardening_spring_uses_the_real_root_of_its_cubic():
    s = lg.System()
    s.velocity_source("Us", "a")
    s.spring("k2", "a", "b")
    s.nonlinear_spring("k", "b", force="k1*x + k3*x**3")
    m = s.state_model(keep_in_tree=["k"])
    (rhs,) = m.rhs
    F, Us, k1, k2, k3 = 0.9, 1.3, 2.0, 3.0, 0.5
    # by hand: x the real root of k3 x^3 + k1 x - F = 0; x' = F'/(k1 + 3 k3 x^2)
    # = Us - F'/k2, so F' = Us / (1/k2 + 1/(k1 + 3 k3 x^2))
    (x,) = [r.real for r in np.roots([k3, 0, k1, -F]) if abs(r.imag) < 1e-12]
    hand = Us / (1 / k2 + 1 / (k1 + 3 * k3 * x ** 2))
    got = complex(rhs.xreplace({sp.Symbol("F_k2"): F, sp.Symbol("Us"): Us, sp.Symbol("k1"): k1,
                                sp.Symbol("k2"): k2, sp.Symbol("k3"): k3}).evalf())
    assert got.real == pytest.approx(hand, rel=1e-12) and abs(got.imag) < 1e-12


def test_dependent_nonlinear_storage_with_an_invertible_law_is_exact():
    s = lg.System()
    s.velocity_source("Us", "a")
    s.spring("k2", "a", "b")
    s.nonlinear_spring("k", "b", force="c1*(exp(x/x0) - 1)")
    m = s.state_model(keep_in_tree=["k"])  # the nonlinear spring dependent
    F, Us = sp.symbols("F_k2 Us")
    c1, k2, x0 = sp.symbols("c1 k2 x0")
    # by hand: x = x0 log(1 + F/c1), so x' = x0 F'/(c1 + F); with x' = U_k =
    # Us - U_k2 and F' = k2 U_k2: F' = k2 Us / (1 + k2 x0 / (c1 + F))
    (rhs,) = m.rhs
    # the dependent spring's displacement is observed: the inverse of its law
    assert sp.simplify(m.observed[sp.Symbol("x_k")] - x0 * sp.log(1 + F / c1)) == 0
    num = {F: 0.7, Us: 1.3, c1: 2.0, k2: 3.0, x0: 0.4}
    hand = 3.0 * 1.3 / (1 + 3.0 * 0.4 / (2.0 + 0.7))
    assert float(rhs.xreplace(num)) == pytest.approx(hand, rel=1e-12)


# ------------------------------------------------------------------ displacement states
def test_track_adds_the_integral_of_the_across_variable():
    s = lg.System()
    s.force_source("F", "v"); s.mass("m", "v"); s.spring("k", "v"); s.damper("b", "v")
    s.track("x_m", of="m")
    m = s.state_model(outputs=["x_m", "k*x_m - F_k"])
    assert m.states[-1] == sp.Symbol("x_m") and m.rhs[-1] == sp.Symbol("U_m")
    assert m.state_branches[-1] == "m"
    # from rest, F_k = k x_m for every trajectory: the output k x_m - F_k stays 0
    r = lg.simulate(m, 5.0, inputs={"F": "sin(2*t)"}, params={"m": 1, "k": 3, "b": 0.4},
                    n_points=51)
    assert np.max(np.abs(r.y[:, 1])) < 1e-6 and np.max(np.abs(r.y[:, 0])) > 0.05


def test_tracked_state_round_trips_through_json():
    s = lg.System("tracked")
    s.torque_source("Ts", "w"); s.inertia("J", "w"); s.track("theta_J", of="J")
    s.nonlinear_torsional_spring("K", "w", torque="K0*sin(theta)")
    back = lg.System.from_json(s.to_json())
    assert dict(back.tracked) == {"theta_J": "J"}
    assert back.elements["K"].state == "theta_K"
    assert back.state_model().rhs == s.state_model().rhs
    assert back.to_dict() == s.to_dict()
    # an old file (no tracked field) still loads
    d = s.to_dict(); del d["graph"]["tracked"]
    assert dict(lg.System.from_dict(d).tracked) == {}
    # copy keeps it, independently
    c = s.copy(); c.remove("J")
    assert dict(s.tracked) == {"theta_J": "J"} and dict(c.tracked) == {}


def test_a_tracked_name_that_clashes_names_both_owners():
    s = lg.System()
    s.force_source("F", "v"); s.mass("m", "v"); s.spring("k", "v", value=2.0)
    with pytest.raises(ElementError, match=r"tracked state 'k'.*name is already an element"):
        s.track("k", of="m")
    with pytest.raises(ElementError, match=r"U_m.*across variable of mass 'm'"):
        s.track("U_m", of="m")
    s.track("x", of="m")
    with pytest.raises(ElementError, match=r"x.*tracked state 'x'"):
        s.resistor("R", "e", "f", symbol="x")
    with pytest.raises(ElementError, match="already tracked"):
        s.track("x", of="k")
    with pytest.raises(ElementError, match="names no element or branch"):
        s.track("y", of="nothing")
    with pytest.raises(ElementError, match="already is the integral"):
        s.nonlinear_spring("k3", "v", force="c*x"); s.track("z", of="k3")


def test_bad_nonlinear_storage_declarations():
    s = lg.System()
    s.force_source("F", "v"); s.mass("m", "v")
    with pytest.raises(ElementError, match=r"'k'.*does not depend on the displacement x"):
        s.nonlinear_spring("k", "v", force="k1*y")
    with pytest.raises(ElementError, match=r"'k'.*must not depend on time"):
        s.nonlinear_spring("k", "v", force="k1*x*t")
    with pytest.raises(ElementError, match=r"'k'.*type= must be"):
        s.nonlinear_storage("k", "v", type="D", law="x")
    with pytest.raises(ElementError, match=r"'k'.*needs force="):
        s.nonlinear_spring("k", "v")
    with pytest.raises(lg.TopologyError, match=r"'mm'.*reference node"):
        s.nonlinear_storage("mm", "v", "w", type="A", law="p/m0")
    # a saved storage element with a bad law field
    s.nonlinear_spring("k", "v", force="k1*x**3")
    d = s.to_dict()
    d["links"][-1]["law"] = "through"
    with pytest.raises(ParseError, match=r"'k'.*'law'"):
        lg.System.from_dict(d)


def test_numeric_fast_path_refuses_nonlinear_storage_and_tracking():
    s = duffing(c=0.3)
    with pytest.raises(ModelError, match=r"'k'.*nonlinear"):
        lg.numeric_state_space(s)
    s = lg.System(); s.force_source("F", "v"); s.mass("m", "v", value=1.0)
    s.track("x_m", of="m")
    with pytest.raises(ModelError, match=r"tracked state x_m"):
        lg.numeric_state_space(s)


def test_derivation_of_nonlinear_storage_states():
    from lineargraph.teaching.trace import derivations

    s = duffing(c=0.3)
    d = derivations(s)
    assert [str(x.steps[0].eq) for x in d] == ["Eq(dU_m/dt, F_m/m)", "Eq(dx_k/dt, U_k)"]
    # dependent nonlinear storage: the derivative of its inverted law
    s = lg.System()
    s.velocity_source("Us", "a")
    s.spring("k2", "a", "b")
    s.nonlinear_spring("k", "b", force="c1*(exp(x/x0) - 1)")
    (d,) = derivations(s, keep_in_tree=["k"])
    assert any("elemental equation of k (dependent storage): U_k = dx_k/dt" in st.reason
               for st in d.steps)
    assert any("d/dt of x_k = x0*log((F_k + c1)/c1)" in st.reason for st in d.steps)
    assert sp.simplify(d.final.rhs - s.state_model(keep_in_tree=["k"]).rhs[0]) == 0


def test_units_of_a_nonlinear_law_and_of_its_states():
    from lineargraph.units import declare
    from lineargraph.units.dimensions import check_dimensions, dimension, unit_table

    s = duffing(c=0.3)
    s.track("x_m", of="m")
    table, _, findings = unit_table(s)
    assert table["k3"] == dimension("N/m^3") and table["k1"] == dimension("N/m")
    assert not [f for f in check_dimensions(s, outputs=["k1*x_m"]) if f.level == "error"]
    # a law whose terms disagree: k1 declared a force, so k1*x is not one
    s = duffing(c=0.3)
    declare(s, k1="N")
    errors = [f for f in check_dimensions(s) if f.level == "error"]
    assert errors and errors[0].element == "k"
    # the inductor's flux linkage is in Wb, so lam0 is
    s = saturating_inductor()
    assert unit_table(s)[0]["lam0"] == dimension("Wb")


def test_element_table_shows_the_law_in_the_energy_variable():
    from lineargraph.teaching.tables import element_table

    rows = {r[0]: r for r in element_table(duffing(c=0.3)).rows}
    assert rows["k"][5] == "F_k = k1*x_k + k3*x_k**3, state x_k"
    assert rows["k"][6] == "k1=2, k3=0.8"  # the state is no parameter


def test_equations_text_counts_both_equations_of_nonlinear_storage():
    from lineargraph.core.printing import equations_text

    text = equations_text(duffing(c=0.3).equations())
    assert "Elemental equations (4):" in text
    assert "  dx_k/dt = U_k    [k]" in text and "  F_k = k1*x_k + k3*x_k**3    [k]" in text
