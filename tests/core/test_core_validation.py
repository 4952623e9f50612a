"""core.validation.validate is a pure check; branch_domains tells unknown domains."""

import copy

import pytest
import sympy as sp

import lineargraph as lg
from lineargraph.core.validation import branch_domains, validate


def _snapshot(system):
    g = system.graph
    return (copy.deepcopy(dict(g.graph)),
            {n: dict(d) for n, d in g.nodes(data=True)},
            [(u, v, k, dict(d)) for u, v, k, d in g.edges(keys=True, data=True)],
            dict(system.values))


def _late_source():
    """A source declared before the elements that fix the domain of its nodes."""
    s = lg.System("late")
    s.across_source("Es", "a", "b")
    s.resistor("R", "a", "c")
    s.capacitor("C", "c", "b")
    return s


def test_validate_does_not_change_the_system():
    s = _late_source()
    assert s.branch("Es")[2]["domain"] is None
    before = _snapshot(s)
    assert validate(s) is None
    assert _snapshot(s) == before
    assert s.branch("Es")[2]["domain"] is None


def test_validate_does_not_change_the_system_when_it_fails():
    s = _late_source()
    s.resistor("R2", "b", "d")  # 'd' touched by one branch only
    before = _snapshot(s)
    with pytest.raises(lg.TopologyError, match="node 'd' is touched only by branch 'R2'"):
        validate(s)
    assert _snapshot(s) == before


def test_branch_domains_tells_unknown_domains_without_writing_them():
    s = _late_source()
    before = _snapshot(s)
    branches, nodes = branch_domains(s)
    assert branches == {"Es": "electrical", "R": "electrical", "C": "electrical"}
    assert nodes == {"a": "electrical", "b": "electrical", "c": "electrical"}
    assert _snapshot(s) == before


def test_system_records_the_domains_validation_tells():
    s = _late_source()
    # the state model of the late-declared source is the usual RC charge
    m = s.state_model()
    assert [str(x) for x in m.states] == ["V_C"]
    assert s.branch("Es")[2]["domain"] == "electrical"
    Es, R, C, V_C = sp.symbols("Es R C V_C")
    assert (m.rhs[0] - (Es - V_C) / (R * C)).simplify() == 0


def test_a_source_between_two_domains_is_named():
    s = lg.System("mixed")
    s.across_source("Es", "a", "v")
    s.resistor("R", "a", "gnd_e")
    s.damper("B", "v")
    with pytest.raises(lg.TopologyError, match="element 'Es' joins node 'a' \\(electrical\\) "
                                               "to node 'v' \\(translational\\)"):
        validate(s)


def test_a_branch_of_unknown_domain_is_named():
    s = lg.System("floating")
    s.across_source("Es", "a", "b")
    s.through_source("Is", "a", "b")
    with pytest.raises(lg.TopologyError, match="element 'Es': cannot tell its domain"):
        validate(s)


def test_an_empty_system_is_refused_by_name():
    with pytest.raises(lg.TopologyError, match="system 'empty' has no elements"):
        validate(lg.System("empty"))
