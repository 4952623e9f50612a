"""Random networks with nonlinear storage and modulated two-ports (issue 17),
checked against the cross-check's own nonlinear descriptor equations.

The networks are those of :func:`test_oracle_properties.valid_network`
(every domain, dependent storage, two-ports between domains, several
sources), with calls rewritten as they are declared (:class:`Nonlinear`):

* about a third of the storage elements become nonlinear storage
  (:meth:`lineargraph.System.nonlinear_storage`) of the same type, with a
  law of the energy variable ``e`` drawn from a stiffening cubic
  ``e/k + c*e**3`` and ``a*sinh(e/b)`` (whose inverse is unique, so that
  it can be dependent storage);
* about half of the transformers and gyrators become modulated, their
  modulus ``N*(2 + sin(x))`` or ``N*(1 + c*x**2)`` of a state: a tracked
  displacement of an element declared before (:meth:`~lineargraph.System.track`),
  a nonlinear storage element's energy variable, or (now and then) an
  input.

Each derived model is evaluated at 3 random states, inputs and parameter
values: the engine's branch values (``model.observed``) and their time
derivatives (by the chain rule from the engine's rhs) must satisfy every
one of the cross-check's nonlinear descriptor equations
(:func:`crosscheck.check_point`: each storage law with its derivative, the
modulated two-ports' full laws at the point's states, the tracked states'
derivatives, Kirchhoff's laws) to 1e-8 of the point's scale.  A network
the engine refuses must be refused with a :class:`~lineargraph.ModelError`
that names one of the rewritten elements (a law it cannot invert as
dependent storage), or else the same network with the original linear
elements must be one the cross-check finds singular or improper.  At least
half of the networks must be derived (the check is not vacuous).

Counts: 40 networks by default, 200 under ``LINEARGRAPH_FULL=1`` (the
option of the README's testing section; not run by CI: it takes much
longer than the quick run, the largest networks composing several cubic
inverses).  Hypothesis draws the
same networks every run (``derandomize=True``); the numbers come from
``numpy.random.default_rng`` seeded by the network's size.
"""

import re

import numpy as np
import pytest
import sympy as sp
from hypothesis import given, settings
from hypothesis import strategies as st
from test_oracle_properties import COMMON, FULL, SEED, Builder, limited, valid_network

import crosscheck as cc
import lineargraph as lg
from lineargraph.core.laws import TRANSFORMER, CausalEquation
from lineargraph.exceptions import ModelError

N_NETWORKS = 200 if FULL else 40

#: storage kinds of the random networks: (energy type, domain)
STORAGE = {
    "capacitor": ("A", "electrical"), "inductor": ("T", "electrical"),
    "mass": ("A", "translational"), "spring": ("T", "translational"),
    "inertia": ("A", "rotational"), "torsional_spring": ("T", "rotational"),
    "fluid_capacitance": ("A", "fluid"), "fluid_inertance": ("T", "fluid"),
    "thermal_capacitance": ("A", "thermal"),
}
LAWS = ["e/k_{n} + c_{n}*e**3", "a_{n}*sinh(e/b_{n})"]
MODULI = ["N_{n}*(2 + sin({x}))", "N_{n}*(1 + c_{n}*{x}**2)"]


class Nonlinear(Builder):
    """A :class:`Builder` that rewrites some storage elements into nonlinear
    storage and some two-ports into modulated ones as they are declared;
    ``self.linear`` receives every original call (the linear skeleton)."""

    def __init__(self, draw):
        super().__init__("random nonlinear")
        self.draw = draw
        self.linear = lg.System("linear skeleton")
        self.rewritten = []

    def __call__(self, method, *args, **kwargs):
        getattr(self.linear, method)(*args, **kwargs)
        draw = self.draw
        if method in STORAGE and draw(st.integers(0, 2)) == 0:
            name, n1, n2 = args
            etype, domain = STORAGE[method]
            law = draw(st.sampled_from(LAWS)).format(n=name)
            self.rewritten.append(name)
            return super().__call__("nonlinear_storage", name, n1, n2, type=etype, law=law,
                                    domain=domain, var="e")
        if method in ("transformer", "gyrator") and draw(st.booleans()):
            name = args[0]
            x = self._modulating_variable()
            if x is not None:
                modulus = draw(st.sampled_from(MODULI)).format(n=name, x=x)
                self.rewritten.append(name)
                return super().__call__(method, *args[:3], modulus, modulated=True, **kwargs)
        return super().__call__(method, *args, **kwargs)

    def _modulating_variable(self):
        """A state (or, one time in five, an input) for a modulus: a new
        tracked state of a one-port declared before, or an existing state."""
        draw, s = self.draw, self.s
        if s.input_names() and draw(st.integers(0, 4)) == 0:
            return draw(st.sampled_from(sorted(s.input_names())))
        states = sorted(s.state_names())
        ports = sorted(e.name for e in s.elements.values()
                       if not e.etype.is_two_port and e.state is None)
        if states and (not ports or draw(st.booleans())):
            return draw(st.sampled_from(states))
        if not ports:
            return None
        x = self.name("th")
        super().__call__("track", x, of=draw(st.sampled_from(ports)))
        return x


#: complex-step size: d/dt f(x(t)) = Im f(x + i H xdot) / H, exact to rounding
H = 1e-30


def _evaluator(model, system):
    """The engine's branch values and their time derivatives at a point:
    ``model.observed`` and ``model.rhs`` lambdified (with common
    subexpressions: a dependent cubic law's real root is large), the
    derivatives of the observed values along the engine's rhs by the
    complex step (no symbolic differentiation: the cross-check's
    :func:`crosscheck.engine_rates` does the same by the chain rule, too
    slowly for the largest of these models)."""
    obs = {str(k): e for k, e in model.observed.items() if not str(k).endswith("/dt")}
    params = sorted(system.parameter_names())
    args = list(model.states) + list(model.inputs) + [sp.Symbol(p) for p in params]
    dots = {sp.Symbol(f"d{u}/dt"): 0 for u in model.inputs}  # inputs held constant
    f_obs = sp.lambdify(args, [sp.sympify(e).xreplace(dots) for e in obs.values()], cse=True)
    f_rhs = sp.lambdify(args, [sp.sympify(e).xreplace(dots) for e in model.rhs], cse=True)
    names = [x.name for x in model.states]

    def at(states, inputs, vals):
        z = np.array([states[n] for n in names] + [inputs[u.name] for u in model.inputs]
                     + [vals[p] for p in params], dtype=complex)
        xdot = np.real(np.array(f_rhs(*z), dtype=complex))
        z[:len(names)] += 1j * H * xdot
        o = np.array(f_obs(*z), dtype=complex)
        point = {**dict(zip(obs, o.real)), **states, **inputs}
        rates = {**dict(zip(obs, o.imag / H)), **dict(zip(names, xdot))}
        return point, rates

    return at


def _check(b, counts):
    rng = np.random.default_rng([SEED, len(b.calls), b.n])
    try:
        model = b.s.state_model()
    except ModelError as exc:
        named = [n for n in b.rewritten if re.search(rf"'{re.escape(n)}'", str(exc))]
        if not named:
            kind = cc.classify(b.linear, rng)
            assert kind in ("singular", "improper"), (
                f"engine refused a network whose linear skeleton is regular, naming none of "
                f"the nonlinear elements {b.rewritten}: {exc}\n{b.code()}")
        counts["refused"] += 1
        return
    at = _evaluator(model, b.s)
    vals = {n: float(rng.uniform(0.5, 2.0)) for n in b.s.parameter_names()}
    for _ in range(3):
        states = {x.name: float(rng.uniform(-1.0, 1.0)) for x in model.states}
        inputs = {u.name: float(rng.uniform(-1.0, 1.0)) for u in model.inputs}
        point, rates = at(states, inputs, vals)
        try:
            cc.check_point(b.s, point, vals, rates, tol=1e-8)
        except cc.Mismatch as exc:
            raise AssertionError(f"{exc}\nreproducer:\n{b.code()}") from None
    counts["derived"] += 1
    counts["nonlinear"] += bool(b.rewritten)


def test_random_nonlinear_networks_satisfy_the_crosschecks_equations():
    counts = {"derived": 0, "refused": 0, "nonlinear": 0}

    @settings(max_examples=N_NETWORKS, **COMMON)
    @given(valid_network(builder=Nonlinear))
    def run(b):
        with limited(b, "nonlinear"):
            _check(b, counts)

    run()
    print(f"random nonlinear networks: {counts}")  # shown with -s
    n = counts["derived"] + counts["refused"]
    assert n >= N_NETWORKS
    # not vacuous: most networks are derived, and most derived ones are nonlinear
    assert counts["derived"] >= n // 2, counts
    assert counts["nonlinear"] >= counts["derived"] // 2, counts


# ------------------------------------------------------------ planted errors
def _network(calls, rewritten):
    """A :class:`Builder` of ``calls`` (method, args, kwargs), checked as the
    random networks are."""
    b = Builder("planted")
    for method, args, kwargs in calls:
        b(method, *args, **kwargs)
    b.rewritten, b.linear = rewritten, None
    return b


#: dependent nonlinear storage: a sinh spring in series with a linear one on a
#: moving mass (the mass and the earlier-declared linear spring are the states)
SERIES_SPRINGS = [("force_source", ("F", "v"), {}), ("mass", ("m", "v"), {}),
                  ("spring", ("k2", "v", "w"), {}), ("damper", ("d", "v"), {}),
                  ("nonlinear_storage", ("k", "w"), dict(type="T", law="F0*sinh(e/x0)",
                                                         var="e", domain="translational"))]
#: a modulated transformer (ratio of a tracked angle) with storage on both sides
MODULATED = [("torque_source", ("Ts", "w"), {}), ("inertia", ("J", "w"), {}),
             ("rot_damper", ("B", "w"), {}), ("track", ("th", ), dict(of="J")),
             ("transformer", ("arm", ("y", "gnd_t"), ("w", "gnd_r"), "N*(2 + sin(th))"),
              dict(modulated=True)),
             ("spring", ("ky", "y"), {}), ("damper", ("dy", "y"), {})]


def test_the_planted_networks_pass_unplanted():
    counts = {"derived": 0, "refused": 0, "nonlinear": 0}
    _check(_network(SERIES_SPRINGS, ["k"]), counts)
    _check(_network(MODULATED, ["arm"]), counts)
    assert counts == {"derived": 2, "refused": 0, "nonlinear": 2}


def test_a_wrong_inverse_rate_of_dependent_storage_is_caught(monkeypatch):
    # the inverse function theorem's rate 1/phi'(e) of dependent nonlinear
    # storage, 1 % off
    rate = CausalEquation.energy_rate_value
    monkeypatch.setattr(CausalEquation, "energy_rate_value",
                        lambda self, value: None if rate(self, value) is None
                        else sp.Rational(101, 100) * rate(self, value))
    b = _network(SERIES_SPRINGS, ["k"])
    assert b.s.normal_tree().dependent == ("k",)
    with pytest.raises(AssertionError, match="law of|derivative"):
        _check(b, {"derived": 0, "refused": 0, "nonlinear": 0})


def test_a_modulated_ratio_off_by_a_tenth_of_a_percent_is_caught(monkeypatch):
    # the engine's modulated transformers use 1.001 N(x), the cross-check N(x)
    causal = TRANSFORMER.causal

    def wrong(branches, in_tree, p, element=None, *args, **kwargs):
        if element is not None and element.modulated:
            p = sp.Rational(1001, 1000) * p
        return causal(branches, in_tree, p, element, *args, **kwargs)

    monkeypatch.setattr(TRANSFORMER, "causal", wrong)
    with pytest.raises(AssertionError, match="law of arm"):
        _check(_network(MODULATED, ["arm"]), {"derived": 0, "refused": 0, "nonlinear": 0})
