"""The modelling DSL: a :class:`System` is a networkx graph of branches.

Every element is added as one keyed edge of a :class:`networkx.MultiDiGraph`
(a two-port as two edges, one per port, tagged with the same element
name).  The edge attributes are plain data, so the graph is the model and
round-trips through JSON (see :mod:`lineargraph.core.io`).

Edge attributes
---------------
``element``  name of the element the branch belongs to
``kind``     kind name, a key of :data:`lineargraph.core.elements.KINDS`
``domain``   domain name, a key of :data:`lineargraph.core.domains.DOMAINS`
``etype``    energy type code: ``A``, ``T``, ``D``, ``SA``, ``ST``, ``TF``, ``GY``
``port``     0 for a one-port, 1 or 2 for the ports of a two-port
``param``    the parameter as an expression string (None for sources)
``value``    for a source, its value as an expression string (or None)
``law``      for a nonlinear dissipator, ``"through"`` or ``"across"``
``law_expr`` the nonlinear law as an expression string
``order``    declaration index of the element (ties in the normal tree)

Node attribute ``domain`` holds each node's domain name.  Graph attributes
hold the system's name, its parameter values and tree requests.

Examples
--------
>>> import lineargraph as lg
>>> s = lg.System("RC")
>>> s.voltage_source("Vs", "a", "gnd_e")
>>> s.resistor("R", "a", "b")
>>> s.capacitor("C", "b")
>>> sorted(s.graph.edges(keys=True))
[('a', 'b', 'R'), ('a', 'gnd_e', 'Vs'), ('b', 'gnd_e', 'C')]
>>> s.state_model().rhs
(-V_C/(C*R) + Vs/(C*R),)
"""

import math
import numbers

import networkx as nx
import sympy as sp

from .domains import DOMAINS, domain_of_ground, get_domain
from .elements import KINDS, Element, EnergyType
from .._api import check_kwargs, suggest
from ..exceptions import ElementError, ParameterError, TopologyError
from .parsing import IDENTIFIER, to_expr

__all__ = ["System"]

_GROUNDED = {"mass", "inertia", "fluid_capacitance", "thermal_capacitance"}
_RESERVED = {"t", "pi", "E", "I", "oo", "S", "N", "O", "Q"}


def _check_name(name, what="element"):
    if not isinstance(name, str) or not IDENTIFIER.match(name):
        raise ElementError(
            f"{what} name {name!r} is not valid: use letters, digits and '_', "
            "starting with a letter"
        )
    if name in _RESERVED:
        raise ElementError(f"{what} name {name!r} is reserved (it clashes with a sympy name)")


def _node(n, element):
    if isinstance(n, bool) or not isinstance(n, (str, int)):
        raise TopologyError(f"element {element!r}: node {n!r} must be a string or an integer")
    return str(n)


class System:
    """A lumped multi-domain system declared element by element.

    Parameters
    ----------
    name : str, optional
        A title, used in printouts and drawings.

    Notes
    -----
    One-port methods take ``(name, n1, n2=None, value=None)``: the branch
    runs from ``n1`` to ``n2`` (its across variable is ``x(n1) - x(n2)``;
    its through variable flows from ``n1`` to ``n2`` inside the element).
    ``n2`` defaults to the domain's reference node (``gnd_e``, ``gnd_t``,
    ``gnd_r``, ``gnd_f``, ``gnd_th``).  ``value`` is the parameter's value in
    SI units (a number), or a string with a unit such as ``"0.0263 mH"``
    (needs pint), or None to keep it symbolic.  The parameter symbol is the
    element's name unless ``symbol=`` names another.

    Examples
    --------
    >>> import lineargraph as lg
    >>> s = lg.System("mass-spring-damper")
    >>> s.force_source("F", "v")
    >>> s.mass("m", "v"); s.spring("k", "v"); s.damper("b", "v")
    >>> s.state_model().rhs
    (F/m - F_k/m - U_m*b/m, U_m*k)
    """

    def __init__(self, name="system"):
        if not isinstance(name, str):
            raise ElementError(f"system name must be a string, got {name!r}")
        self.graph = nx.MultiDiGraph(name=name)
        self._elements = {}
        self.values = {}
        self.grounds = set()
        self.keep_in_tree = []
        self.keep_in_links = []
        self._cache = {}

    # ------------------------------------------------------------------ basics
    @property
    def name(self):
        return self.graph.graph.get("name", "system")

    @property
    def elements(self):
        """The declared elements, in declaration order (a dict by name)."""
        return dict(self._elements)

    @property
    def branches(self):
        """Branch keys in declaration order."""
        return [b for e in self._elements.values() for b in e.branches]

    def branch(self, key):
        """The edge ``(n1, n2, attrs)`` of branch ``key``.

        Parameters
        ----------
        key : str
            Branch name.
        """
        # O(1) through an index of the edges, checked against the live graph on
        # every use (so direct graph edits can never return a stale edge).
        index = self.__dict__.get("_branch_index")
        hit = index.get(key) if index is not None else None
        if hit is not None:
            u, v, d = hit
            try:
                if self.graph._adj[u][v][key] is d:
                    return hit
            except KeyError:
                pass
        index = {k: (u, v, d) for u, v, k, d in self.graph.edges(keys=True, data=True)}
        self._branch_index = index
        if key in index:
            return index[key]
        raise ElementError(f"no branch named {key!r}; branches: {', '.join(self.branches)}")

    def __repr__(self):
        return (f"<System {self.name!r}: {len(self._elements)} elements, "
                f"{self.graph.number_of_edges()} branches, {self.graph.number_of_nodes()} nodes>")

    def _changed(self):
        self._cache.clear()

    def copy(self):
        """An independent copy of the system."""
        from .io import from_dict, to_dict

        return from_dict(to_dict(self))

    # ----------------------------------------------------------- low level add
    def _ground(self, domain, element):
        if domain is None:
            raise TopologyError(
                f"element {element!r}: cannot default the second node to a reference node "
                "because the domain is unknown; give both nodes or domain="
            )
        return domain.ground

    def _node_domain(self, node):
        d = self.graph.nodes[node].get("domain") if node in self.graph else None
        if d is None:
            g = domain_of_ground(node)
            return g.name if g else None
        return d

    def _claim(self, node, domain, element):
        """Give ``node`` the domain ``domain`` (or check it has it)."""
        if domain is None:
            if node not in self.graph:
                self.graph.add_node(node, domain=self._node_domain(node))
            return
        have = self._node_domain(node)
        if have is not None and have != domain.name:
            raise TopologyError(
                f"element {element!r} ({domain.name}) is joined to node {node!r}, "
                f"which belongs to the {have} domain"
            )
        if node not in self.graph:
            self.graph.add_node(node)
        self.graph.nodes[node]["domain"] = domain.name

    def _infer_domain(self, nodes, domain, element):
        if domain is not None:
            return get_domain(domain)
        found = {self._node_domain(n) for n in nodes} - {None}
        if len(found) > 1:
            raise TopologyError(
                f"element {element!r} joins nodes of different domains: "
                + ", ".join(f"{n!r} ({self._node_domain(n)})" for n in nodes)
            )
        return DOMAINS[found.pop()] if found else None

    def _set_value(self, symbol, value, element, positive=True):
        if value is None:
            return
        if isinstance(value, str):
            from .quantities import to_si  # optional: needs pint

            kind = self._elements[element].kind if element in self._elements else None
            value = to_si(value, element=element, expected=self._expected_unit(element, kind))
        if isinstance(value, sp.Basic):
            if not value.is_number:
                raise ParameterError(f"element {element!r}: value {value} is not a number")
            value = float(value)
        if isinstance(value, bool) or not isinstance(value, numbers.Real):
            raise ParameterError(f"element {element!r}: value {value!r} is not a number")
        value = float(value)
        if not math.isfinite(value):
            raise ParameterError(f"element {element!r}: value of {symbol} is not finite ({value})")
        if positive and value <= 0:
            raise ParameterError(
                f"element {element!r}: parameter {symbol} must be positive, got {value}"
            )
        if not positive and value == 0:
            raise ParameterError(f"element {element!r}: parameter {symbol} must not be zero")
        self.values[str(symbol)] = value

    def _expected_unit(self, element, kind):
        if kind is None:
            return None
        from .quantities import parameter_unit

        return parameter_unit(self, element)

    def _register(self, element, edges):
        if element.name in self._elements:
            raise ElementError(f"duplicate element name {element.name!r}")
        existing = self._used_names()
        for b in element.branches:
            if b in existing:
                raise ElementError(f"element {element.name!r}: branch name {b!r} is already used")
        order = len(self._elements)
        self._elements[element.name] = element
        existing.add(element.name)
        existing.update(element.branches)
        for (u, v, key, attrs) in edges:
            self.graph.add_edge(u, v, key=key, order=order, element=element.name, **attrs)
        self._changed()

    def _used_names(self):
        """The set of element and branch names in use (kept up to date by
        :meth:`_register` and :meth:`remove`; rebuilt if the elements were
        changed behind their back)."""
        used = self.__dict__.get("_names")
        if used is None or self.__dict__.get("_names_n") != len(self._elements):
            used = set(self.branches) | set(self._elements)
            self._names = used
        self._names_n = len(self._elements) + 1  # count after the pending registration
        return used

    # ------------------------------------------------------------ one-ports
    def add(self, kind, name, n1, n2=None, value=None, *, symbol=None, domain=None, **kwargs):
        """Add a linear one-port of kind ``kind`` (a key of
        :data:`lineargraph.core.elements.KINDS`).

        Parameters
        ----------
        kind : str
            ``"capacitor"``, ``"mass"``, ``"spring"``, ``"resistor"`` ...
        name : str
            Element name; also the branch key and the default parameter symbol.
        n1, n2 : str
            Nodes; ``n2`` defaults to the domain's reference node.
        value : float or str, optional
            Parameter value in SI units, or a string with a unit.
        symbol : str, optional
            Name of the parameter symbol (default: ``name``).
        domain : str, optional
            Only for checking: must equal the kind's domain.

        Examples
        --------
        >>> import lineargraph as lg
        >>> s = lg.System()
        >>> s.add("resistor", "R1", "a", "b", 10.0)
        >>> s.values
        {'R1': 10.0}
        """
        check_kwargs(self.add, kwargs, stage=ElementError)
        if kind not in KINDS:
            raise ElementError(f"element {name!r}: unknown element kind {kind!r}"
                               f"{suggest(kind, KINDS)}")
        k = KINDS[kind]
        if k.domain is None or k.etype not in (EnergyType.A, EnergyType.T, EnergyType.D):
            raise ElementError(
                f"element {name!r}: kind {kind!r} is not a linear one-port; use its own method"
            )
        _check_name(name)
        dom = DOMAINS[k.domain]
        if domain is not None and get_domain(domain) is not dom:
            raise ElementError(f"element {name!r}: a {kind} belongs to the {dom.name} domain, not {domain}")
        n1 = _node(n1, name)
        n2 = dom.ground if n2 is None else _node(n2, name)
        if n1 == n2:
            raise TopologyError(f"element {name!r} joins node {n1!r} to itself")
        if kind in _GROUNDED and not self._is_ground(n2, dom):
            raise TopologyError(
                f"element {name!r}: a {kind} connects its node to the {dom.name} reference "
                f"node ({dom.ground!r}, or one declared with System.ground); got {n2!r}"
            )
        sym = symbol if symbol is not None else name
        _check_name(sym, "symbol")
        self._claim(n1, dom, name)
        self._claim(n2, dom, name)
        el = Element(name, k, (name,), param=sp.Symbol(sym))
        self._register(el, [(n1, n2, name, dict(kind=kind, domain=dom.name, etype=k.etype.value,
                                               port=0, param=sym, value=None))])
        try:
            self._set_value(sym, value, name)
        except Exception:
            self.remove(name)
            raise

    def _is_ground(self, node, dom):
        return node == dom.ground or node in self.grounds

    def ground(self, node, domain):
        """Declare ``node`` a reference node of ``domain`` (besides the
        default ``gnd_*`` names).

        Parameters
        ----------
        node : str
            The node.
        domain : str
            Its domain.

        Examples
        --------
        >>> import lineargraph as lg
        >>> s = lg.System(); s.ground("earth", "electrical")
        >>> s.capacitor("C", "a", "earth")
        """
        dom = get_domain(domain)
        node = _node(node, "ground")
        self._claim(node, dom, f"ground {node}")
        self.grounds.add(node)
        self._changed()

    def _one_port(kind):
        k = KINDS[kind]

        def method(self, name, n1, n2=None, value=None, *, symbol=None, **kwargs):
            check_kwargs(method, kwargs, stage=ElementError)
            self.add(kind, name, n1, n2, value, symbol=symbol)

        method.__name__ = kind
        unit = k.param_unit
        method.__doc__ = f"""Add a {kind.replace('_', ' ')} ({k.etype.name}-type, {k.domain}): {k.description}.

        Parameters
        ----------
        name : str
            Element name, branch key and default parameter symbol.
        n1, n2 : str
            Nodes; ``n2`` defaults to ``{DOMAINS[k.domain].ground}``.
        value : float or str, optional
            Parameter value in {unit}, or a string with a unit.
        symbol : str, optional
            Parameter symbol name (default ``name``).

        Examples
        --------
        >>> import lineargraph as lg
        >>> s = lg.System()
        >>> s.{kind}("X", "n1", "{DOMAINS[k.domain].ground}")
        >>> s.graph.edges["n1", "{DOMAINS[k.domain].ground}", "X"]["etype"]
        '{k.etype.value}'
        """
        return method

    capacitor = _one_port("capacitor")
    mass = _one_port("mass")
    inertia = _one_port("inertia")
    fluid_capacitance = _one_port("fluid_capacitance")
    thermal_capacitance = _one_port("thermal_capacitance")
    inductor = _one_port("inductor")
    spring = _one_port("spring")
    torsional_spring = _one_port("torsional_spring")
    fluid_inertance = _one_port("fluid_inertance")
    resistor = _one_port("resistor")
    damper = _one_port("damper")
    rot_damper = _one_port("rot_damper")
    fluid_resistance = _one_port("fluid_resistance")
    thermal_resistance = _one_port("thermal_resistance")
    del _one_port

    def nonlinear(self, name, n1, n2=None, *, domain=None, through=None, across=None,
                  values=None, **kwargs):
        """Add a nonlinear dissipator (D-type) with a user-given law.

        Give exactly one of ``through`` (the through variable as a function
        of the across variable, written with the symbol ``a``) or
        ``across`` (the across variable as a function of the through
        variable, written with the symbol ``f``).  Other symbols in the law
        are parameters; ``values`` maps their names to numbers.

        Parameters
        ----------
        name : str
            Element name and branch key.
        n1, n2 : str
            Nodes; ``n2`` defaults to the domain's reference node.
        domain : str, optional
            The domain (default: inferred from the nodes).
        through, across : str or sympy expression
            The law: the through variable as a function of the across variable ``a``, or the
            across variable as a function of the through variable ``f``; give one.
        values : dict, optional
            Values of the law's parameters by name (this element's declaration).

        Examples
        --------
        >>> import lineargraph as lg
        >>> s = lg.System()
        >>> s.force_source("F", "v"); s.mass("m", "v")
        >>> s.nonlinear("drag", "v", domain="translational", through="c*a**3")
        >>> s.state_model().rhs
        ((F - U_m**3*c)/m,)
        """
        check_kwargs(self.nonlinear, kwargs, stage=ElementError)
        _check_name(name)
        if (through is None) == (across is None):
            raise ElementError(f"element {name!r}: give exactly one of through= or across=")
        n1 = _node(n1, name)
        dom = self._infer_domain([n1] + ([] if n2 is None else [_node(n2, name)]), domain, name)
        n2 = self._ground(dom, name) if n2 is None else _node(n2, name)
        if n1 == n2:
            raise TopologyError(f"element {name!r} joins node {n1!r} to itself")
        which, text = ("through", through) if through is not None else ("across", across)
        expr = to_expr(text, f"element {name!r} law")
        if sp.Symbol("t") in expr.free_symbols:
            raise ElementError(f"element {name!r}: a dissipator law must not depend on time t")
        if dom is not None:
            self._claim(n1, dom, name)
            self._claim(n2, dom, name)
        el = Element(name, KINDS["nonlinear"], (name,), law=(which, expr))
        self._register(el, [(n1, n2, name, dict(
            kind="nonlinear", domain=dom.name if dom else None, etype="D", port=0, param=None,
            value=None, law=which, law_expr=str(expr)))])
        for k, v in (values or {}).items():
            self._set_value(k, v, name, positive=False)

    # -------------------------------------------------------------- sources
    def _source(self, kind, name, n1, n2, value, domain, into):
        _check_name(name)
        n1 = _node(n1, name)
        nodes = [n1] if n2 is None else [n1, _node(n2, name)]
        dom = self._infer_domain(nodes, domain, name)
        if n2 is None:
            g = self._ground(dom, name)
            u, v = (g, n1) if into else (n1, g)
        else:
            u, v = n1, _node(n2, name)
        if u == v:
            raise TopologyError(f"element {name!r} joins node {u!r} to itself")
        expr = to_expr(value, f"source {name!r} value")  # parameters in it stay symbolic
        if dom is not None:
            self._claim(u, dom, name)
            self._claim(v, dom, name)
        else:
            self._claim(u, None, name)
            self._claim(v, None, name)
        k = KINDS[kind]
        el = Element(name, k, (name,), value=expr)
        self._register(el, [(u, v, name, dict(kind=kind, domain=dom.name if dom else None,
                                              etype=k.etype.value, port=0, param=None,
                                              value=None if expr is None else str(expr)))])

    def across_source(self, name, n1, n2=None, value=None, *, domain=None, **kwargs):
        """Add an ideal across source: ``x(n1) - x(n2) = value``.

        Its input symbol is ``name``.  ``value`` (optional) is its default
        signal: a number, a symbol or a sympy expression of ``t``.

        Parameters
        ----------
        name : str
            Element name, branch key and input symbol.
        n1, n2 : str
            Nodes; ``n2`` defaults to the domain's reference node.
        value : float, str or callable, optional
            The source's default value (a number or an expression of ``t``).
        domain : str, optional
            The domain (default: inferred from the nodes).

        Examples
        --------
        >>> import lineargraph as lg
        >>> s = lg.System()
        >>> s.across_source("Vs", "a", "gnd_e", 12.0)
        >>> s.elements["Vs"].value
        12.0000000000000
        """
        check_kwargs(self.across_source, kwargs, stage=ElementError)
        self._source("across_source", name, n1, n2, value, domain, into=False)

    def through_source(self, name, n1, n2=None, value=None, *, domain=None, **kwargs):
        """Add an ideal through source.

        With two nodes the source's value flows from ``n1`` to ``n2``
        through the source, i.e. into node ``n2``.  With one node it flows
        from the reference node into ``n1`` (a force pushing a mass, a
        current into a node).  Through sources are always links.

        Parameters
        ----------
        name : str
            Element name, branch key and input symbol.
        n1, n2 : str
            Nodes; the value flows through the source into ``n2`` (with one node: from the
            reference node into ``n1``).
        value : float, str or callable, optional
            The source's default value (a number or an expression of ``t``).
        domain : str, optional
            The domain (default: inferred from the nodes).

        Examples
        --------
        >>> import lineargraph as lg
        >>> s = lg.System()
        >>> s.through_source("F", "v", domain="translational")
        >>> s.branch("F")[:2]
        ('gnd_t', 'v')
        """
        check_kwargs(self.through_source, kwargs, stage=ElementError)
        self._source("through_source", name, n1, n2, value, domain, into=True)

    def _typed_source(kind, domain):
        def method(self, name, n1, n2=None, value=None, **kwargs):
            check_kwargs(method, kwargs, stage=ElementError)
            self._source(kind, name, n1, n2, value, domain, into=kind == "through_source")

        d = DOMAINS[domain]
        var = d.across if kind == "across_source" else d.through
        method.__doc__ = f"""Add an ideal {var} source ({domain}); see :meth:`{kind}`.

        Parameters
        ----------
        name : str
            Element name, branch key and input symbol.
        n1, n2 : str
            Nodes; ``n2`` defaults to ``{d.ground}``.
        value : float, str or callable, optional
            The source's default value (a number, an expression of ``t``).

        Examples
        --------
        >>> import lineargraph as lg
        >>> s = lg.System(); s.{{}}('u', 'n')
        >>> s.branch('u')[2]['domain']
        '{domain}'
        """
        return method

    voltage_source = _typed_source("across_source", "electrical")
    current_source = _typed_source("through_source", "electrical")
    velocity_source = _typed_source("across_source", "translational")
    force_source = _typed_source("through_source", "translational")
    angular_velocity_source = _typed_source("across_source", "rotational")
    torque_source = _typed_source("through_source", "rotational")
    pressure_source = _typed_source("across_source", "fluid")
    flow_source = _typed_source("through_source", "fluid")
    temperature_source = _typed_source("across_source", "thermal")
    heat_source = _typed_source("through_source", "thermal")
    for _n in ("voltage_source", "current_source", "velocity_source", "force_source",
               "angular_velocity_source", "torque_source", "pressure_source", "flow_source",
               "temperature_source", "heat_source"):
        locals()[_n].__name__ = _n
        locals()[_n].__doc__ = locals()[_n].__doc__.replace("{}", _n)
    del _typed_source, _n

    # ------------------------------------------------------------ two-ports
    def _two_port(self, kind, name, port1, port2, param, value, domains):
        _check_name(name)
        ports = []
        for i, p in enumerate((port1, port2), start=1):
            if not isinstance(p, (tuple, list)) or len(p) != 2:
                raise TopologyError(
                    f"element {name!r}: port {i} must be a pair of nodes (n1, n2), got {p!r}"
                )
            ports.append((_node(p[0], name), _node(p[1], name)))
        for i, (a, b) in enumerate(ports, start=1):
            if a == b:
                raise TopologyError(f"element {name!r}: port {i} joins node {a!r} to itself")
        if set(ports[0]) == set(ports[1]):
            raise TopologyError(
                f"element {name!r}: the two-port is joined to itself "
                f"(both ports on nodes {ports[0][0]!r} and {ports[0][1]!r})"
            )
        doms = list(domains) if domains is not None else [None, None]
        if len(doms) != 2:
            raise ElementError(f"element {name!r}: domains= must name two domains")
        doms = [self._infer_domain(list(p), d, name) for p, d in zip(ports, doms)]
        expr = to_expr(param if param is not None else name, f"element {name!r} parameter")
        if expr.free_symbols & {sp.Symbol("t")}:
            raise ElementError(f"element {name!r}: a two-port parameter must not depend on time")
        k = KINDS[kind]
        branches = (f"{name}_1", f"{name}_2")
        edges = []
        for i, ((u, v), d) in enumerate(zip(ports, doms), start=1):
            self._claim(u, d, name)
            self._claim(v, d, name)
            edges.append((u, v, branches[i - 1], dict(kind=kind, domain=d.name if d else None,
                                                      etype=k.etype.value, port=i,
                                                      param=str(expr), value=None)))
        el = Element(name, k, branches, param=expr)
        self._register(el, edges)
        if value is not None:
            syms = sorted(expr.free_symbols, key=str)
            if len(syms) != 1:
                self.remove(name)
                raise ParameterError(
                    f"element {name!r}: value= needs a parameter with one symbol, got {expr}"
                )
            try:
                self._set_value(syms[0], value, name, positive=False)
            except Exception:
                self.remove(name)
                raise

    def transformer(self, name, port1, port2, ratio=None, *, value=None, domains=None, **kwargs):
        """Add an ideal transformer: ``a1 = N*a2`` and ``f2 = -N*f1``.

        Parameters
        ----------
        name : str
            Element name; its branches are ``name_1`` and ``name_2``.
        port1, port2 : tuple of two nodes
            Each port's ``(n1, n2)``.
        ratio : str or sympy.Expr, optional
            The ratio ``N`` (default: a symbol named ``name``), a symbol name
            such as ``"Kt"`` or an expression such as ``"1/rho"``.
        value : float, optional
            Numeric value of the ratio's symbol.
        domains : pair of str, optional
            Domains of the two ports, when their nodes do not tell.

        Examples
        --------
        A DC motor, electrical port first: ``V = Kt*Omega``, ``T = -Kt*i``.

        >>> import lineargraph as lg
        >>> s = lg.System()
        >>> s.transformer("motor", ("c", "gnd_e"), ("w", "gnd_r"), "Kt")
        >>> s.elements["motor"].branches
        ('motor_1', 'motor_2')
        """
        check_kwargs(self.transformer, kwargs, stage=ElementError)
        self._two_port("transformer", name, port1, port2, ratio, value, domains)

    def gyrator(self, name, port1, port2, modulus=None, *, value=None, domains=None, **kwargs):
        """Add an ideal gyrator: ``a1 = G*f2`` and ``a2 = -G*f1``.

        Parameters
        ----------
        name : str
            Element name.
        port1, port2 : (str, str)
            The node pairs of the two ports.
        modulus : str, optional
            Name of the symbol of the gyrator modulus ``G`` (as ``ratio`` of
            :meth:`transformer`).
        value : float or str, optional
            The modulus' value.
        domains : (str, str), optional
            The ports' domains (default: inferred from the nodes).

        Examples
        --------
        >>> import lineargraph as lg
        >>> s = lg.System()
        >>> s.gyrator("gy", ("a", "gnd_e"), ("b", "gnd_e"), "G")
        >>> s.graph.edges["b", "gnd_e", "gy_2"]["etype"]
        'GY'
        """
        check_kwargs(self.gyrator, kwargs, stage=ElementError)
        self._two_port("gyrator", name, port1, port2, modulus, value, domains)

    def piston(self, name, mech_port, fluid_port, area=None, *, value=None, **kwargs):
        """Add a piston of area ``A`` between a translational and a fluid
        port: a gyrator of modulus ``1/A``, so ``Q = A*U`` and the force on
        the mechanical node is ``A*P`` (thesis eqs. 4.19-4.20 written
        with the correct flow ``Q = A*U``; the thesis' ``Q = U/A`` has the
        wrong dimension).

        Parameters
        ----------
        name : str
        mech_port, fluid_port : tuple of two nodes
        area : str, optional
            Name of the area symbol (default ``name``).
        value : float, optional
            Area in m^2.

        Examples
        --------
        >>> import lineargraph as lg
        >>> s = lg.System()
        >>> s.piston("pst", ("v", "gnd_t"), ("p", "gnd_f"), "A")
        >>> s.elements["pst"].param
        1/A
        """
        check_kwargs(self.piston, kwargs, stage=ElementError)
        sym = area if area is not None else name
        if not isinstance(sym, str):
            raise ElementError(f"element {name!r}: area= must be a symbol name")
        _check_name(sym, "symbol")
        self._two_port("gyrator", name, mech_port, fluid_port, f"1/{sym}", None,
                       ("translational", "fluid"))
        self._elements[name].extra["piston_area"] = sym
        for e in self.graph.edges(keys=True, data=True):
            if e[3]["element"] == name:
                e[3]["piston_area"] = sym
        if value is not None:
            self._set_value(sym, value, name, positive=True)

    # ------------------------------------------------------------- editing
    def remove(self, name):
        """Remove element ``name`` (both branches of a two-port).

        Parameters
        ----------
        name : str
            Element name.

        Examples
        --------
        >>> import lineargraph as lg
        >>> s = lg.System(); s.resistor("R", "a", "b"); s.remove("R")
        >>> len(s.elements)
        0
        """
        if name not in self._elements:
            raise ElementError(f"no element named {name!r}")
        el = self._elements.pop(name)
        for u, v, k in list(self.graph.edges(keys=True)):
            if k in el.branches:
                self.graph.remove_edge(u, v, k)
        for n in [n for n in self.graph.nodes if self.graph.degree(n) == 0 and n not in self.grounds]:
            self.graph.remove_node(n)
        # re-number declaration order
        rank = {name: i for i, name in enumerate(self._elements)}
        for u, v, k, d in self.graph.edges(keys=True, data=True):
            if d["element"] in rank:
                d["order"] = rank[d["element"]]
        self._changed()

    def set_values(self, values=None, **kwargs):
        """Set numeric values of parameters and of source inputs by symbol name.

        Parameters
        ----------
        values : dict, optional
            Name to value (a number, or a string with a unit).
        **kwargs
            More name-value pairs.

        Examples
        --------
        >>> import lineargraph as lg
        >>> s = lg.System(); s.resistor("R", "a", "b"); s.set_values(R=2.0)
        >>> s.values["R"]
        2.0
        """
        vals = dict(values or {}, **kwargs)
        known = self.parameter_names() | self.input_names()
        for k, v in vals.items():
            if k not in known:
                raise ParameterError(f"unknown parameter {k!r}{suggest(k, known)}")
            owner = self._owner_of(k)
            el = self._elements.get(owner)
            positive = el is not None and el.kind.etype in (EnergyType.A, EnergyType.T, EnergyType.D) \
                and el.law is None
            if el is not None and el.extra.get("piston_area") == k:
                positive = True
            if k in self.input_names():
                if isinstance(v, str):
                    v = to_expr(v, f"input {k!r}")
                if isinstance(v, sp.Basic) and not v.is_number:
                    self._elements[k] = Element(el.name, el.kind, el.branches, value=v)
                    self.values.pop(k, None)
                    continue
                if isinstance(v, bool) or not isinstance(v, numbers.Real) or not math.isfinite(v):
                    raise ParameterError(f"input {k!r}: value {v!r} is not a finite number")
                self.values[k] = float(v)  # an input may be zero or negative
            else:
                self._set_value(k, v, owner, positive=positive)
        self._changed()

    def _owner_of(self, symbol):
        for e in self._elements.values():
            if e.name == symbol and e.kind.etype.is_source:
                return e.name
            if e.param is not None and sp.Symbol(symbol) in e.param.free_symbols:
                return e.name
            if e.law is not None and sp.Symbol(symbol) in e.law[1].free_symbols:
                return e.name
        return None

    def parameter_names(self):
        """Names of all parameter symbols (not inputs), as a set."""
        names = set()
        for e in self._elements.values():
            if e.param is not None:
                names |= {s.name for s in e.param.free_symbols}
            if e.law is not None:
                names |= {s.name for s in e.law[1].free_symbols} - {"a", "f"}
            if e.value is not None:
                names |= {s.name for s in e.value.free_symbols} - {"t"}
        return names - self.input_names()

    def input_names(self):
        """Names of the inputs (one per source), as a set."""
        return {e.name for e in self._elements.values() if e.kind.etype.is_source}

    # ------------------------------------------------------------- pipeline
    def validate(self):
        """Check the system; raise the package's own error naming what is
        wrong.  Returns the system itself.

        >>> import lineargraph as lg
        >>> s = lg.System(); s.voltage_source("Vs", "a"); s.resistor("R", "a", "b")
        >>> s.validate()
        Traceback (most recent call last):
        ...
        lineargraph.exceptions.TopologyError: node 'b' is touched only by branch 'R'; did you mean 'a'?
        """
        from .validation import branch_domains, validate

        if self.graph.number_of_edges():
            # the check is pure; the system records the domains it tells (unknown ones resolved)
            branches, nodes = branch_domains(self)
            for u, v, k, d in self.graph.edges(keys=True, data=True):
                d["domain"] = branches[k]
            for n, dom in nodes.items():
                self.graph.nodes[n]["domain"] = dom
        validate(self)
        return self

    def _cached(self, key, fn):
        if key not in self._cache:
            self._cache[key] = fn()
        return self._cache[key]

    def normal_tree(self, keep_in_tree=None, keep_in_links=None):
        """The normal tree (see :func:`lineargraph.core.tree.normal_tree`).

        Parameters
        ----------
        keep_in_tree, keep_in_links : sequence of str, optional
            Branches to keep in the tree and in the links.
        """
        from .tree import normal_tree

        kt = tuple(self.keep_in_tree if keep_in_tree is None else keep_in_tree)
        kl = tuple(self.keep_in_links if keep_in_links is None else keep_in_links)
        return self._cached(("tree", kt, kl), lambda: normal_tree(self, kt, kl))

    def variables(self, keep_in_tree=None, keep_in_links=None):
        """Primary, secondary and state variables (see :mod:`lineargraph.core.classification`).

        Parameters
        ----------
        keep_in_tree, keep_in_links : sequence of str, optional
            Tree requests (default: the system's own).
        """
        from .classification import variables

        return variables(self, self.normal_tree(keep_in_tree, keep_in_links))

    def equations(self, keep_in_tree=None, keep_in_links=None):
        """Elemental, continuity and compatibility equations
        (see :func:`lineargraph.core.formulation.equations`).

        Parameters
        ----------
        keep_in_tree, keep_in_links : sequence of str, optional
            Tree requests (default: the system's own).
        """
        from .formulation import equations

        tree = self.normal_tree(keep_in_tree, keep_in_links)
        return self._cached(("eqs", tree.tree, tree.links), lambda: equations(self, tree))

    def state_model(self, outputs=None, keep_in_tree=None, keep_in_links=None):
        """The symbolic state model (see :func:`lineargraph.core.reduction.state_model`).

        Parameters
        ----------
        outputs : sequence of str, optional
            Output variables (names of branch variables, states or inputs).
        keep_in_tree, keep_in_links : sequence of str, optional
            Tree requests (default: the system's own).
        """
        from .reduction import state_model

        tree = self.normal_tree(keep_in_tree, keep_in_links)
        outs = tuple(str(o) for o in outputs) if outputs is not None else ()
        key = ("model", tree.tree, tree.links, outs)
        if outputs is not None and not all(isinstance(o, str) for o in outputs):
            return state_model(self, tree, outputs=outputs)
        return self._cached(key, lambda: state_model(self, tree, outputs=outputs))

    def draw(self, view="all", **kwargs):
        """Draw the linear graph, normal tree and links (see :func:`lineargraph.teaching.drawing.draw`);
        returns a matplotlib Figure.

        Parameters
        ----------
        view : str
            ``"all"``, ``"graph"``, ``"tree"`` ... (see :func:`lineargraph.teaching.draw`).
        **kwargs
            Options of :func:`lineargraph.teaching.draw`.
        """
        from ..teaching.drawing import draw

        return draw(self, view, **kwargs)

    # ------------------------------------------------------------------ I/O
    def to_json(self, **kwargs):
        """The system as a JSON string (networkx node-link data).

        Parameters
        ----------
        **kwargs
            Options of :func:`lineargraph.core.io.to_json`.
        """
        from .io import to_json

        return to_json(self, **kwargs)

    @classmethod
    def from_json(cls, text):
        """Read a system from a JSON string written by :meth:`to_json`.

        Parameters
        ----------
        text : str
            JSON written by :meth:`to_json`.
        """
        from .io import from_json

        return from_json(text)

    def save(self, path):
        """Write the system to a JSON file.

        Parameters
        ----------
        path : str or path-like
            The JSON file to write.
        """
        from .io import save

        save(self, path)
