"""Issue 12, item 13: a saved system with contradictory data is refused on
load, and every load error names the element (or node) and the field."""

import copy
import json

import pytest

import lineargraph as lg
from lineargraph.exceptions import ElementError, ParseError


def _system():
    s = lg.System("contradictions")
    s.voltage_source("Vs", "a", value=1.0)
    s.resistor("R", "a", "b", 2.0)
    s.capacitor("C", "b", value=1.0)
    s.transformer("tf", ("b", "gnd_e"), ("w", "gnd_r"), "n", value=2.0)
    s.inertia("J", "w", value=1.0)
    s.gyrator("gy", ("p", "gnd_f"), ("v", "gnd_t"), "G", value=1.0)
    s.fluid_capacitance("Cf", "p", value=1.0)
    s.mass("m", "v", value=1.0)
    s.nonlinear("d", "v", through="k*a", values={"k": 1.0})
    return s


BASE = _system().to_dict()


def _link(d, element, port=None):
    return next(e for e in d["links"]
                if e["element"] == element and (port is None or e["port"] == port))


def _load(edit):
    d = copy.deepcopy(BASE)
    edit(d)
    return lg.System.from_json(json.dumps(d))


def test_the_unedited_file_loads():
    s = _load(lambda d: None)
    assert s.state_model().rhs == _system().state_model().rhs


@pytest.mark.parametrize("version", [2, 0, "1", 1.0, None, True])
def test_an_unknown_version_is_refused(version):
    with pytest.raises(ParseError, match=rf"field 'graph.version' is {version!r}; this "
                                         r"lineargraph reads version 1"):
        _load(lambda d: d["graph"].update(version=version))


@pytest.mark.parametrize("kind,etype", [("resistor", "D"), ("inductor", "T"),
                                        ("current_source", None)])
def test_a_second_link_for_a_one_port_is_refused(kind, etype):
    def edit(d):
        extra = dict(_link(d, "R"), kind=kind, target="c")
        if etype is None:
            extra.pop("etype")
        d["links"].append(extra)
    with pytest.raises(ParseError, match=r"element 'R': 2 links for a resistor, which has one "
                                         r"branch \(a duplicate branch or a duplicate element"):
        _load(edit)


def test_a_duplicate_element_name_across_kinds_is_refused():
    def edit(d):  # a second element called C, a two-port this time
        for e in d["links"]:
            if e["element"] == "gy":
                e["element"] = "C"
    with pytest.raises(ParseError, match=r"element 'C': 3 links"):
        _load(edit)


@pytest.mark.parametrize("element,port,field,value", [
    ("R", None, "law", "through"), ("R", None, "value", "3"), ("R", None, "law_expr", "a"),
    ("Vs", None, "param", "Q1"), ("d", None, "param", "zz"), ("d", None, "value", "2"),
    ("tf", 1, "law", "across"), ("tf", 2, "value", "3"), ("C", None, "friction", None),
])
def test_fields_contradicting_the_kind_are_refused(element, port, field, value):
    if field == "friction":  # already refused before this item; the message names the field
        value = {"Fs": 1.0}
    with pytest.raises(ParseError, match=rf"element '{element}': field '{field}' "
                                         r"(does not belong|belongs to a friction)"):
        _load(lambda d: _link(d, element, port).update({field: value}))


@pytest.mark.parametrize("element,port,value,match", [
    ("R", None, "fluid", r"element 'R': field 'domain' is 'fluid', but an element of kind "
                         r"'resistor' is electrical"),
    ("gy", 2, "electrical", r"element 'gy' \(fields 'source', 'target' and 'domain'\): "
                            r"element 'gy' \(electrical\) is joined to node 'gnd_t'"),
    ("R", None, "blah", r"element 'R': field 'domain' names an unknown domain 'blah'"),
    ("Vs", None, "electrica", r"element 'Vs': field 'domain' names an unknown domain "
                              r"'electrica'; did you mean 'electrical'"),
    ("tf", 2, "blah", r"element 'tf': field 'domain' names an unknown domain"),
])
def test_a_domain_contradicting_the_kind_or_unknown_is_refused(element, port, value, match):
    error = lg.TopologyError if element == "gy" else ParseError  # the DSL's domain check
    with pytest.raises(error, match=match):
        _load(lambda d: _link(d, element, port).update(domain=value))


def test_a_node_domain_contradicting_its_elements_or_unknown_is_refused():
    def node(d, n):
        return next(x for x in d["nodes"] if x["id"] == n)
    with pytest.raises(ParseError, match=r"nodes: node 'a': field 'domain' names an unknown"):
        _load(lambda d: node(d, "a").update(domain="blah"))
    with pytest.raises(ParseError, match=r"nodes: node 'a': field 'domain' is 'fluid', but its "
                                         r"elements make it electrical"):
        _load(lambda d: node(d, "a").update(domain="fluid"))


@pytest.mark.parametrize("field,value,match", [
    ("port", 1, r"element 'R': field 'port' is 1, but a resistor has port 0"),
    ("key", "R2", r"element 'R': field 'key' is 'R2'"),
])
def test_ports_and_keys_contradicting_the_kind_are_refused(field, value, match):
    with pytest.raises(ParseError, match=match):
        _load(lambda d: _link(d, "R").update({field: value}))
    with pytest.raises(ParseError, match=r"element 'tf': field 'port' is the same"):
        _load(lambda d: _link(d, "tf", 2).update(port=1))


@pytest.mark.parametrize("value", ["", "1A", 5])
def test_an_empty_or_bad_piston_area_is_refused_naming_the_field(value):
    with pytest.raises(ParseError, match=rf"element 'gy': field 'piston_area' must be a symbol "
                                         rf"name, got {value!r}"):
        _load(lambda d: _link(d, "gy", 1).update(piston_area=value))


def test_older_piston_files_with_the_area_on_both_ports_still_load():
    s = lg.System(); s.piston("pst", ("v", "gnd_t"), ("p", "gnd_f"), "A", value=0.5)
    s.mass("m", "v", value=1.0); s.fluid_capacitance("Cf", "p", value=1.0)
    d = s.to_dict()
    for e in d["links"]:
        if e["element"] == "pst":  # the format before pistons were a kind
            e.update(kind="gyrator", piston_area="A")
            e.pop("area", None)
    loaded = lg.System.from_json(json.dumps(d))
    assert loaded.elements["pst"].kind.name == "piston" and loaded.values["A"] == 0.5
    _link(d, "pst", 2)["piston_area"] = "B"
    with pytest.raises(ParseError, match=r"element 'pst': field 'piston_area' does not belong "
                                         r"to the second port"):
        lg.System.from_json(json.dumps(d))


@pytest.mark.parametrize("element,field,value,match", [
    ("R", "param", "pi", r"element 'R': field 'param': symbol name 'pi' is reserved"),
    ("tf", "param", "t", r"element 'tf' \(field 'param'\): a two-port parameter must not "
                         r"depend on time"),
    ("Vs", "value", "1/0", r"element 'Vs'.*field 'value'"),
    ("R", "source", "b", r"element 'R' \(fields 'source' and 'target'\): .*joins node 'b' "
                         r"to itself"),
])
def test_symbol_and_declaration_errors_name_the_element_and_the_field(element, field, value,
                                                                       match):
    with pytest.raises(lg.LineargraphError, match=match):
        _load(lambda d: _link(d, element, 1 if element == "tf" else None).update(
            {field: value}))


@pytest.mark.parametrize("name,match", [
    ("1R", r"links\[\d+\]: field 'element': element name '1R' is not valid"),
    ("pi", r"links\[\d+\]: field 'element': element name 'pi' is reserved"),
])
def test_a_bad_element_name_names_the_field(name, match):
    with pytest.raises(ElementError, match=match):
        _load(lambda d: _link(d, "R").update(element=name))


def test_a_ground_of_unknown_domain_names_the_ground_and_the_field():
    s = lg.System(); s.ground("earth", "electrical"); s.capacitor("C", "a", "earth", 1.0)
    d = s.to_dict()
    next(x for x in d["nodes"] if x["id"] == "earth")["domain"] = "blah"
    with pytest.raises(ParseError, match=r"graph.grounds: ground 'earth': field 'domain'"):
        lg.System.from_json(json.dumps(d))
    with pytest.raises(ElementError, match=r"ground 'x': unknown domain 'blah'"):
        s.ground("x", "blah")
    with pytest.raises(ElementError, match=r"element 'u': unknown domain 'blah'"):
        s.across_source("u", "n1", "n2", domain="blah")
