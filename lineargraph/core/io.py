"""Saving and loading systems.

A saved system is networkx node-link JSON of the system graph (edge
attributes as documented in :mod:`lineargraph.core.system`), with graph
attributes ``name``, ``values``, ``grounds``, ``keep_in_tree`` and
``keep_in_links``, and ``format: "lineargraph-system"``, ``version: 1``.
Loading one never executes anything: expressions are read with
:func:`lineargraph.core.parsing.parse_expr` (a whitelist grammar).

A model file is Python (code, run when loaded): it defines
``build(parameter_set=...)`` returning a System, or a module-level
``system``; :func:`load_model` imports it by path.

Examples
--------
>>> import lineargraph as lg
>>> s = lg.System("RC"); s.voltage_source("Vs", "a"); s.resistor("R", "a", "b", 10.0)
>>> s.capacitor("C", "b")
>>> s2 = lg.System.from_json(s.to_json())
>>> s2.state_model().rhs == s.state_model().rhs, s2.values
(True, {'R': 10.0})
"""

import importlib.util
import json
import os

import networkx as nx

from .elements import KINDS
from .._api import suggest
from ..exceptions import ElementError, LineargraphError, ParseError
from .parsing import parse_expr

__all__ = ["to_dict", "from_dict", "to_json", "from_json", "save", "load", "load_model"]

FORMAT = "lineargraph-system"


def to_dict(system):
    """The system as a JSON-ready dict (node-link data)."""
    data = nx.node_link_data(system.graph, edges="links")
    data["graph"] = {
        "format": FORMAT, "version": 1, "name": system.name,
        "values": dict(system.values), "grounds": sorted(system.grounds),
        "keep_in_tree": list(system.keep_in_tree), "keep_in_links": list(system.keep_in_links),
    }
    if system.graph.graph.get("units"):  # declared units (lineargraph.units.declare)
        data["graph"]["units"] = dict(system.graph.graph["units"])
    data["links"].sort(key=lambda e: (e["order"], e["port"]))
    return data


def to_json(system, indent=1):
    """The system as a JSON string."""
    return json.dumps(to_dict(system), indent=indent)


def _field(d, key, where, types=None, required=True):
    if key not in d:
        if required:
            raise ParseError(f"{where}: missing field {key!r}")
        return None
    v = d[key]
    if v is None and required:
        raise ParseError(f"{where}: field {key!r} must not be null")
    if types is not None and v is not None and not isinstance(v, types):
        raise ParseError(f"{where}: field {key!r} must be {types}, got {type(v).__name__}")
    return v


def from_dict(data):
    """Rebuild a System from :func:`to_dict` output, through the DSL, so
    every check a model file gets applies to a saved system too."""
    from .system import System

    if not isinstance(data, dict):
        raise ParseError("saved system: expected a JSON object")
    graph = _field(data, "graph", "saved system", dict)
    if graph.get("format") != FORMAT:
        raise ParseError(f"saved system: field 'graph.format' must be {FORMAT!r}")
    s = System(str(_field(graph, "name", "graph", str)))
    for n in _field(graph, "grounds", "graph", list, required=False) or []:
        node_list = data.get("nodes", [])
        if not isinstance(node_list, list):
            raise ParseError("saved system: field 'nodes' must be a list")
        nodes = {x.get("id"): x for x in node_list if isinstance(x, dict)}
        if not isinstance(n, str) or not isinstance(nodes.get(n, {}).get("domain"), str):
            raise ParseError(f"graph.grounds: ground {n!r} needs a string name and a node "
                             "with a string 'domain'")
        dom = nodes.get(n, {}).get("domain")
        s.ground(n, dom)
    links = _field(data, "links", "saved system", list)
    by_element = {}
    for i, e in enumerate(links):
        where = f"links[{i}]"
        if not isinstance(e, dict):
            raise ParseError(f"{where}: expected an object")
        name = _field(e, "element", where, str)
        for key in ("order", "port"):
            if key in e and (isinstance(e[key], bool) or not isinstance(e[key], int)):
                raise ParseError(f"{where}: field {key!r} must be an integer")
        by_element.setdefault(name, []).append(e)
    order = sorted(by_element.items(), key=lambda kv: min(x.get("order", 0) for x in kv[1]))
    for name, edges in order:
        where = f"element {name!r}"
        edges.sort(key=lambda x: x.get("port", 0))
        e = edges[0]
        kind = _field(e, "kind", where, str)
        if kind not in KINDS:
            raise ElementError(f"saved system, {where}: field 'kind' names an unknown element "
                               f"kind {kind!r}{suggest(kind, KINDS)}")
        src, dst = _field(e, "source", where), _field(e, "target", where)
        dom = _field(e, "domain", where, str, required=False)
        param = _field(e, "param", where, str, required=False)
        try:
            if kind in ("transformer", "gyrator"):
                if len(edges) != 2:
                    raise ParseError(f"{where}: a {kind} needs two port branches, found {len(edges)}")
                e2 = edges[1]
                p = parse_expr(param, f"{where} field 'param'") if param is not None else None
                ports = ((src, dst), (_field(e2, "source", where), _field(e2, "target", where)))
                doms = (dom, _field(e2, "domain", where, str, required=False))
                if e.get("piston_area"):
                    s.piston(name, ports[0], ports[1], e["piston_area"])
                elif kind == "transformer":
                    s.transformer(name, ports[0], ports[1], p, domains=doms)
                else:
                    s.gyrator(name, ports[0], ports[1], p, domains=doms)
            elif kind in ("across_source", "through_source"):
                val = _field(e, "value", where, str, required=False)
                val = parse_expr(val, f"{where} field 'value'") if val is not None else None
                getattr(s, kind)(name, src, dst, val, domain=dom)
            elif kind == "nonlinear":
                which = _field(e, "law", where, str)
                if which not in ("through", "across"):
                    raise ParseError(f"{where}: field 'law' must be 'through' or 'across'")
                law = parse_expr(_field(e, "law_expr", where, str), f"{where} field 'law_expr'")
                s.nonlinear(name, src, dst, domain=dom, **{which: law})
            else:
                if param is not None and not param.isidentifier():
                    raise ParseError(f"{where}: field 'param' must be a symbol name, got {param!r}")
                s.add(kind, name, src, dst, symbol=param)
        except ParseError:
            raise
        except LineargraphError as exc:
            raise type(exc)(f"saved system, {exc}") from None
    vals = _field(graph, "values", "graph", dict, required=False) or {}
    for k, v in vals.items():
        if not isinstance(v, (int, float)) or isinstance(v, bool):
            raise ParseError(f"graph.values: value of {k!r} must be a number")
    if vals:
        s.set_values(vals)
    for name, edges in order:  # friction metadata of through sources (lineargraph.sim.friction)
        meta = edges[0].get("friction")
        if meta is not None:
            if not isinstance(meta, dict) or set(meta) - {"Fs", "Bv", "vs", "smooth"}:
                raise ParseError(f"element {name!r}: field 'friction' must be an object with "
                                 "keys Fs, Bv, vs, smooth")
            from ..sim.friction import mark

            mark(s, name, **meta)
    units = _field(graph, "units", "graph", dict, required=False)
    if units:
        from ..units.dimensions import declare

        bad = [k for k, u in units.items() if not isinstance(u, str)]
        if bad:
            raise ParseError(f"graph.units: unit of {bad[0]!r} must be a string")
        declare(s, units)
    for key in ("keep_in_tree", "keep_in_links"):
        req = list(_field(graph, key, "graph", list, required=False) or [])
        if not all(isinstance(b, str) for b in req):
            raise ParseError(f"graph.{key}: must be a list of branch or element names")
        setattr(s, key, req)
    return s


def from_json(text):
    """Read a System from a JSON string."""
    try:
        data = json.loads(text)
    except (json.JSONDecodeError, TypeError, ValueError, RecursionError) as exc:
        # ValueError: an integer of more than 4300 digits; RecursionError: deep nesting
        raise ParseError(f"saved system: not valid JSON ({exc})") from None
    return from_dict(data)


def save(system, path):
    """Write ``system`` to ``path`` as JSON.

    Parameters
    ----------
    system : System
        The system.
    path : str or path-like
        The JSON file to write.
    """
    with open(path, "w", encoding="utf-8") as fh:
        fh.write(to_json(system))


def load(path):
    """Read a System from a JSON file written by :func:`save`.

    Parameters
    ----------
    path : str or path-like
        The JSON file.
    """
    try:
        with open(path, encoding="utf-8") as fh:
            text = fh.read()
    except OSError as exc:
        raise ParseError(f"cannot read {path}: {exc}") from None
    return from_json(text)


def load_model(path, parameter_set=None):
    """Load a model: a Python model file (code, executed) or a saved JSON
    system (data, never executed).

    Parameters
    ----------
    path : str
        ``.py`` model file or ``.json`` saved system.
    parameter_set : str, optional
        For a model file with named parameter sets, the one to use
        (default: the file's own default).

    Returns
    -------
    System
    """
    from .system import System

    if str(path).endswith(".json"):
        if parameter_set is not None:
            raise ParseError("a saved JSON system has no named parameter sets")
        return load(path)
    if not os.path.exists(path):
        raise ParseError(f"no model file {path!r}")
    name = "lineargraph_model_" + os.path.splitext(os.path.basename(path))[0]
    spec = importlib.util.spec_from_file_location(name, path)
    if spec is None or spec.loader is None:
        raise ParseError(f"cannot load model file {path!r} (expected a .py or .json file)")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    if hasattr(mod, "build"):
        sets = getattr(mod, "PARAMETER_SETS", None)
        if parameter_set is not None:
            if sets is not None and parameter_set not in sets:
                raise ParseError(
                    f"model {path!r} has no parameter set {parameter_set!r}; "
                    f"it has: {', '.join(sets)}")
            system = mod.build(parameter_set)
        else:
            system = mod.build()
    elif isinstance(getattr(mod, "system", None), System):
        if parameter_set is not None:
            raise ParseError(f"model {path!r} has no named parameter sets")
        system = mod.system
    else:
        raise ParseError(f"model file {path!r} defines neither build() nor a System named 'system'")
    if not isinstance(system, System):
        raise ParseError(f"model file {path!r}: build() did not return a System")
    return system
