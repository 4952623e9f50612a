"""The state equations' affine route against the general route (issue 14).

``reduction._affine_rhs`` writes the state equations of a linear network
with monomial coefficients from linear forms (no expression built,
substituted and collected); the general route builds each state
equation, substitutes the solved unknowns and collects it
(``reduction._collect``).  Both must give the same expressions to the last
symbol: the same ``srepr`` of every state equation, the same ``A`` and
``B`` (entries and sympy domain), the same printed model.  Checked on the
random valid networks of :mod:`test_oracle_properties` (every domain,
two-ports, algebraic loops, dependent storage: those the affine route
leaves to the general one), on the shared systems of ``tests/systems.py``,
on nonlinear and float-coefficient systems (left to the general route),
and on the built-in models; the route must be taken on most linear networks (the
comparison is not vacuous).
"""

import pytest
import sympy as sp
from hypothesis import given, settings
from test_oracle_properties import COMMON, valid_network

import lineargraph as lg
import systems
from lineargraph.core import reduction
from lineargraph.core.generators import msd_chain, rlc_ladder
from lineargraph.exceptions import ModelError

N_NETWORKS = 60


def _general(*args):
    return None


def _matrix_key(M):
    return sp.srepr(M), str(M._rep.domain)


def _both(s, monkeypatch, taken):
    """The model of ``s`` by the affine route (where it applies) and by the
    general route only, as comparable data; None when the network is refused."""
    real = reduction._affine_rhs

    def spy(*args):
        out = real(*args)
        taken.append(out is not None)
        return out

    out = []
    for route in (spy, _general):
        monkeypatch.setattr(reduction, "_affine_rhs", route)
        try:
            m = reduction.state_model(s)
        except ModelError as exc:
            out.append(str(exc))
            continue
        d = {"rhs": [sp.srepr(e) for e in m.rhs], "text": str(m), "params": m.parameters,
             "latex": m._repr_latex_()}
        if m.is_linear:
            d["A"], d["B"] = _matrix_key(m.A), _matrix_key(m.B)
        out.append(d)
    monkeypatch.setattr(reduction, "_affine_rhs", real)
    return out


def test_affine_route_is_the_general_route_on_random_networks(monkeypatch):
    taken = []
    compared = [0]

    @settings(max_examples=N_NETWORKS, **COMMON)
    @given(valid_network())
    def run(b):
        fast, general = _both(b.s, monkeypatch, taken)
        assert fast == general, b.code()
        compared[0] += 1

    run()
    assert compared[0] >= N_NETWORKS
    # not vacuous: the route is taken on part of these networks, and left
    # to the general route on others (their algebraic loops; dependent
    # storage does not reach it)
    assert sum(taken) >= 5, (sum(taken), len(taken))
    assert not all(taken)


def _nonlinear_systems():
    s1 = systems.mass_damper()
    s1.nonlinear("d", "v", domain="translational", through="c*a**3")
    s2 = systems.free_mass()
    s2.nonlinear_spring("k", "v", force="k1*x + k3*x**3")
    s3 = systems.rc()
    s3.transformer("T", ("b", 0), ("d", 0), "0.5*N")
    s3.resistor("R3", "d")
    return [s1, s2, s3, systems.capacitor_loop(), systems.inductor_cutset(),
            systems.piston_system(), systems.gear_two_inertias(), systems.chapter4()]


def test_what_the_affine_route_leaves_to_the_general_route(monkeypatch):
    # nonlinear laws, nonlinear storage, dependent storage, a coefficient
    # with a float: the general route; the results are the same either way
    for s in _nonlinear_systems():
        taken = []
        fast, general = _both(s, monkeypatch, taken)
        assert fast == general, s.name
    for s in _nonlinear_systems()[:3]:
        taken = []
        _both(s, monkeypatch, taken)
        assert taken == [False], s.name


@pytest.mark.parametrize("name", sorted(name for name in dir(systems)
                                        if callable(getattr(systems, name))
                                        and getattr(getattr(systems, name), "__module__", "")
                                        == "systems"))
def test_affine_route_is_the_general_route_on_the_shared_systems(name, monkeypatch):
    fast, general = _both(getattr(systems, name)(), monkeypatch, [])
    assert fast == general


@pytest.mark.parametrize("name", sorted(lg.builtin_models()))
def test_affine_route_is_the_general_route_on_the_builtin_models(name, monkeypatch):
    fast, general = _both(lg.load_model(name), monkeypatch, [])
    assert fast == general


def test_the_ladders_take_the_affine_route_and_give_their_known_equations(monkeypatch):
    for s in (rlc_ladder(3), msd_chain(3), rlc_ladder(4, values=None)):
        taken = []
        fast, general = _both(s, monkeypatch, taken)
        assert taken == [True]
        assert fast == general
    # the two-section ladder, written out by hand (Kirchhoff on each loop
    # and node): di_Lk/dt = (V_C(k-1) - R_k i_Lk - V_Ck)/L_k, V_C0 = Vs;
    # dV_Ck/dt = (i_Lk - i_L(k+1))/C_k, i_L3 = 0
    m = rlc_ladder(2).state_model()
    iL1, VC1, iL2, VC2, Vs = sp.symbols("i_L1 V_C1 i_L2 V_C2 Vs")
    R1, L1, C1, R2, L2, C2 = sp.symbols("R1 L1 C1 R2 L2 C2")
    expected = [(Vs - R1 * iL1 - VC1) / L1, (iL1 - iL2) / C1,
                (VC1 - R2 * iL2 - VC2) / L2, iL2 / C2]
    assert m.states == (iL1, VC1, iL2, VC2)
    for got, want in zip(m.rhs, expected):
        assert sp.expand(got - want) == 0
    assert [str(e) for e in m.rhs] == [
        "-R1*i_L1/L1 - V_C1/L1 + Vs/L1", "i_L1/C1 - i_L2/C1",
        "-R2*i_L2/L2 + V_C1/L2 - V_C2/L2", "i_L2/C2"]
