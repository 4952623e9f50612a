"""The modelling DSL: a :class:`System` is a networkx graph of branches.

Every element is added as one keyed edge of a :class:`networkx.MultiDiGraph`
(a two-port as two edges, one per port, tagged with the same element
name).  The graph is the one source of truth: the edge attributes are
plain data (strings, numbers), and the :class:`~lineargraph.core.elements.Element`
objects of :attr:`System.elements` are derived from them (cached, dropped on
every change).  So the graph is the model, and it round-trips through JSON
(:meth:`System.to_dict`, :mod:`lineargraph.core.io`) and :meth:`System.copy`
unchanged.  Change a system through its methods only (the DSL,
:meth:`System.set_values`, :meth:`System.set_friction`, :meth:`System.remove`).

Edge attributes
---------------
``element``  name of the element the branch belongs to
``kind``     kind name, a key of :data:`lineargraph.core.elements.KINDS`
``domain``   domain name, a key of :data:`lineargraph.core.domains.DOMAINS`
``etype``    energy type code: ``A``, ``T``, ``D``, ``SA``, ``ST``, ``TF``, ``GY``
``port``     0 for a one-port, 1 or 2 for the ports of a two-port
``order``    declaration index of the element (ties in the normal tree)

Element data, on the element's first branch only (a one-port's branch, a
two-port's port 1):

``param``    the parameter as an expression string (None for sources)
``value``    for a source, its value as an expression string (or None)
``law``      for a nonlinear dissipator, ``"through"`` or ``"across"``; for
             nonlinear storage ``"storage"``
``law_expr`` the nonlinear law as an expression string
``state``    for nonlinear storage, the name of its state (energy variable)
``modulated`` for a modulated transformer or gyrator, ``True``
``area``     for a piston, the name of its area symbol (``param`` is ``1/area``)
``friction`` for a friction element, its data ``{"Fs", "Bv", "vs", "smooth"}``

Node attribute ``domain`` holds each node's domain name.  Graph attribute
``name`` is the system's name, ``units`` its declared units
(:func:`lineargraph.units.declare`), ``tracked`` its tracked states
(:meth:`System.track`: state name to branch key); the parameter values, reference nodes
and tree requests are attributes of the :class:`System`.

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

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
import functools
import os
import json
import math
import numbers
from types import MappingProxyType
from typing import TYPE_CHECKING, Any, NoReturn, TypeVar

import networkx as nx
import sympy as sp

from .domains import DOMAINS, domain_of_ground, get_domain
from .elements import ENERGY_VARIABLES, KINDS, Element, EnergyType, Friction, friction_number
from ..exceptions import (ElementError, LineargraphError, ParameterError, ParseError,
                          TopologyError, UnitError)
from .parsing import FUNCTIONS, IDENTIFIER, REFUSED_NAMES, expr_text, parse_expr, to_expr
from .printing import kind_phrase
from .parameters import checked_range
from .quantities import dimension, parameter_dimension, parameter_unit, to_si
from .classification import variables
from .formulation import equations
from .reduction import state_model
from .tree import normal_tree
from .validation import branch_domains, check_nodes
from .views import resolve_view
from .._api import Names, Node, Port, Value, check_kwargs, checked_arguments, suggest

if TYPE_CHECKING:
    from .classification import Variables
    from .formulation import EquationSet
    from .model import StateModel
    from .tree import NormalTree

T = TypeVar("T")

__all__ = ["System", "ParameterValues"]

FORMAT = "lineargraph-system"
#: The versions of the saved format this package reads (it writes the last).
VERSIONS = (1,)
#: Element data fields of an edge (on the element's first branch).
_DATA_FIELDS = ("param", "value", "law", "law_expr", "area", "friction", "state", "modulated")
#: The element data fields a saved element may have, by kind or energy type
#: (``piston_area``: older files' piston, a gyrator; ``friction``: older
#: files' friction element, a through source).
_KIND_FIELDS = {
    "nonlinear": {"law", "law_expr"}, "friction": {"value", "friction"},
    "nonlinear_A": {"law", "law_expr", "state"}, "nonlinear_T": {"law", "law_expr", "state"},
    "through_source": {"value", "friction"},
    "gyrator": {"param", "area", "piston_area", "modulated"},
    "piston": {"param", "area", "piston_area"},
    EnergyType.ACROSS_SOURCE: {"value"}, EnergyType.THROUGH_SOURCE: {"value"},
    EnergyType.A: {"param"}, EnergyType.T: {"param"}, EnergyType.D: {"param"},
    EnergyType.TRANSFORMER: {"param", "modulated"}, EnergyType.GYRATOR: {"param", "modulated"},
}

_GROUNDED = {"mass", "inertia", "fluid_capacitance", "thermal_capacitance"}
#: Names no element or symbol may take: time, the names sympy's parser
#: reads as its own objects, and the names :mod:`lineargraph.core.parsing`
#: does not read as symbols (``pi``, ``E`` and the function names).
_RESERVED = {"t", "pi", "E", "I", "oo", "S", "N", "O", "Q"} | set(REFUSED_NAMES) | set(FUNCTIONS)
#: Identifiers :func:`parse_expr` does not read as a plain symbol.
_NOT_SYMBOLS = {"pi"} | set(REFUSED_NAMES) | set(FUNCTIONS)


def _check_name(name, what="element"):
    if not isinstance(name, str) or not IDENTIFIER.match(name) or not name[0].isalpha():
        raise ElementError(
            f"{what} name {name!r} is not valid: use letters, digits and '_', "
            "starting with a letter"
        )
    if name in _RESERVED:
        raise ElementError(f"{what} name {name!r} is reserved (it clashes with a sympy name"
                           + (" or a function of expressions" if name in FUNCTIONS else "") + ")")


def _domain(domain, element):
    """The domain called ``domain``, or an :class:`ElementError` naming ``element``."""
    try:
        return get_domain(domain)
    except ElementError as exc:
        raise ElementError(f"element {element!r}: {exc}" if not element.startswith("ground")
                           else f"{element}: {exc}") from None


def _node(n, element):
    if isinstance(n, bool) or not isinstance(n, (str, int)):
        raise TopologyError(f"element {element!r}: node {n!r} must be a string or an integer")
    return str(n)


@functools.lru_cache(maxsize=65536)
def _parsed(text):
    """The expression of a stored expression string (memoised: the element
    view of a graph is rebuilt after every change)."""
    if IDENTIFIER.match(text) and text not in _NOT_SYMBOLS:
        return sp.Symbol(text)
    return parse_expr(text, "stored expression")


def _symbol_names(text):
    """The names of the free symbols of the stored expression string
    ``text``, sorted: ``text`` itself when it is a plain symbol (no sympy
    object is made; the per-element cost of :meth:`System.add` at scale),
    else those of :func:`_parsed`."""
    if IDENTIFIER.match(text) and text not in _NOT_SYMBOLS:
        return (text,)
    return tuple(sorted(s.name for s in _parsed(text).free_symbols))


def _float_finite(number):
    """Whether the real sympy ``number`` is a finite float."""
    try:
        return math.isfinite(float(number))
    except (OverflowError, TypeError):
        return False


def _rule(symbol, owner):
    """``(element name or None, rule)`` of parameter ``symbol`` owned by
    ``owner`` (``(element name, its stored data)`` or None, as
    :meth:`System._owners` gives): positive for a linear one-port's value and
    a piston's area, nonzero otherwise (:meth:`System.parameter_rules`)."""
    if owner is None:
        return (None, "nonzero")
    name, d = owner
    positive = d.get("area") == symbol or (  # (a stored symbol is its name)
        KINDS[d["kind"]].etype in (EnergyType.A, EnergyType.T, EnergyType.D)
        and d.get("law") is None)
    return (name, "positive" if positive else "nonzero")


def _stored(expr, element, what):
    """The string that stores ``expr`` in the graph; refuses an expression
    that its string would not give back (so a system holds nothing it
    cannot save)."""
    if expr.has(sp.I, sp.oo, sp.zoo, sp.nan) or (
            expr.is_number and (expr.is_real is not True or expr.is_finite is not True)):
        raise ParameterError(f"element {element!r}: {what} {expr} is not a finite real number")
    if expr.is_number and not _float_finite(expr):  # exact but beyond a float: 10**400
        raise ParameterError(f"element {element!r}: {what} is not a finite number (too large "
                             "for a float)")
    text = expr_text(expr)
    try:
        back = _parsed(text)
    except ParseError:
        back = None
    if back != expr:
        raise ElementError(f"element {element!r}: {what} {text} cannot be stored (only numbers, "
                           "symbols, + - * / ** and the functions of "
                           "lineargraph.core.parsing.FUNCTIONS)")
    return text


def _finite(value, symbol, where):
    """``value`` as a finite float, or :class:`ParameterError` naming
    ``where`` (the element, parameter or input) and the symbol."""
    if isinstance(value, sp.Basic):
        if not value.is_number or not value.is_real:
            raise ParameterError(f"{where}: value {value} is not a real number")
        value = float(value)
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise ParameterError(f"{where}: value {value!r} is not a number")
    try:
        value = float(value)
    except OverflowError:
        raise ParameterError(f"{where}: value of {symbol} is not finite (too large for a "
                             "float)") from None
    if not math.isfinite(value):
        raise ParameterError(f"{where}: value of {symbol} is not finite ({value})")
    return value


#: Branch-variable letters of every domain: a branch of a domain not yet
#: known claims the names its variables may take in any of them.
_BRANCH_LETTERS = tuple(sorted({x for d in DOMAINS.values()
                                for x in (d.across_letter, d.through_letter)}))
#: The law's own variables (the across ``a`` and the through ``f``), not parameters.
_LAW_VARIABLES = {"a", "f"}


def _law_variables(law):
    """The symbols a law of kind ``law`` (the ``law`` field: ``"through"``,
    ``"across"``, ``"storage"`` or None) writes the element's own variables
    as: ``a`` and ``f`` in a nonlinear dissipator's law; none in a storage
    law, which is written in its energy variable (there ``a`` and ``f`` are
    parameters like any other)."""
    return frozenset() if law == "storage" else _LAW_VARIABLES


def _claims(name, kind, branches, data):
    """The names element ``name`` of kind ``kind`` gives its model, as
    ``(name, role, phrase)``: its name (a source's is its input), the
    across and through variables of its ``branches`` (``(key, domain)``
    pairs), the parameter symbols of its element ``data`` (parameter, law,
    source value) and a friction element's friction parameters
    (:meth:`Friction.symbol_names`)."""
    k = KINDS[kind]
    out = [(name, "input", "input") if k.etype.is_source else (name, "name", "name")]
    for key, dom in branches:
        port = "" if key == name else f" (port {key})"
        if dom is not None:
            d = DOMAINS[dom]
            out += [(d.across_name(key), "across", "across variable" + port),
                    (d.through_name(key), "through", "through variable" + port)]
        else:  # unknown domain: every name its variables may get
            out += [(f"{x}_{key}", "branch", "branch variable name" + port)
                    for x in _BRANCH_LETTERS]
    state = data.get("state")
    if state is not None:  # nonlinear storage: its state, and a law that may use others
        out.append((state, "state", "state (energy variable)"))
    for field, skip in (("param", ()), ("law_expr", _law_variables(data.get("law"))),
                        ("value", ("t",))):
        text = data.get(field)
        if text is not None:
            # a modulated two-port's modulus and a storage law may use states and inputs
            role, phrase = (("modulus", "modulus symbol") if data.get("modulated") else
                            ("modulus", "law symbol") if state is not None and field == "law_expr"
                            else ("parameter", "parameter symbol"))
            out += [(sym, role, phrase) for sym in _symbol_names(text)
                    if sym not in skip and sym != state]
    if kind == "friction":
        out += [(n, "friction", "friction parameter") for n in Friction.symbol_names(name)]
    return out


def _holders(entry):
    """The owners of a name-index entry (``System._names``, ``_params``), in
    the order they came: none, one (the entry is its name) or several."""
    return () if entry is None else (entry,) if isinstance(entry, str) else tuple(entry)


def _claimed(stored):
    """The claims ``(name, role, phrase)`` of an entry of ``System._claims``
    (``(kind, name1, role1, phrase1, ...)``)."""
    return zip(stored[1::3], stored[2::3], stored[3::3])


def _hold(index, name, owner):
    """Record ``owner`` as a holder of ``name`` in ``index``."""
    held = index.get(name)
    if held is None:
        index[name] = owner
    elif isinstance(held, str):
        if held != owner:
            index[name] = {held: None, owner: None}
    else:
        held[owner] = None


def _release(index, name, owner):
    """Drop ``owner`` from the holders of ``name`` in ``index``."""
    held = index.get(name)
    if held is None:
        return
    if isinstance(held, str):
        if held == owner:
            del index[name]
        return
    held.pop(owner, None)
    if len(held) == 1:
        index[name] = next(iter(held))
    elif not held:
        del index[name]


#: The roles a modulus or storage-law symbol may share a name with: it is a
#: parameter, a state (tracked, or a nonlinear storage element's) or an input.
_MODULUS_SHARES = {"modulus", "parameter", "state", "input"}


def _clash_hint(role1, role2):
    """What to do about a clash of the roles ``role1`` and ``role2``."""
    roles = {role1, role2}
    if roles == {"parameter", "state"}:
        return ("; a two-port's modulus that depends on a state needs modulated=True, and "
                "a state is no parameter")
    if "modulus" in roles:
        return ("; a modulus or storage law may use states, inputs and parameters, and a "
                "branch variable is none of these (System.track makes the integral of an "
                "across variable a state)")
    return ""


def _shareable(role1, owner1, role2, owner2, params):
    """Whether one name may have both claims: parameter symbols are shared,
    and an element's name may be a parameter symbol if it is one of that
    element's own (``params``: the owners that claim it as a parameter)."""
    roles = {role1, role2}
    if roles == {"parameter"}:
        return True
    if "modulus" in roles and roles <= _MODULUS_SHARES:
        return True
    if roles == {"name", "modulus"}:  # an element's own name in its law or modulus
        return owner1 == owner2
    if roles == {"name", "parameter"}:
        return (owner1 if role1 == "name" else owner2) in params
    return False


class _ElementView(Mapping):
    """The read-only mapping :attr:`System.elements`: each
    :class:`~lineargraph.core.elements.Element` is made from the graph when
    it is first read (a large system's derivations that read a few elements,
    or none, make no object for the others), then kept until the system
    changes (the view is cached on the system like every derived object)."""

    __slots__ = ("_system", "_made")

    def __init__(self, system):
        self._system = system
        self._made = {}

    def __getitem__(self, name):
        el = self._made.get(name)
        if el is None:
            keys = self._system._branch_keys.get(name) if isinstance(name, str) else None
            if keys is None:
                raise KeyError(name)
            el = self._made[name] = self._system._element(name, keys)
        return el

    def __iter__(self):
        return iter(self._system._branch_keys)

    def __len__(self):
        return len(self._system._branch_keys)

    def __contains__(self, name):
        return isinstance(name, str) and name in self._system._branch_keys

    def __repr__(self):
        return repr(dict(self))


class ParameterValues(Mapping):
    """The read-only view of a system's numeric values (symbol name to
    float): :attr:`System.values`.  Change values with
    :meth:`System.set_values`, which checks them and drops the derived
    models.

    Examples
    --------
    >>> import lineargraph as lg
    >>> s = lg.System(); s.resistor("R", "a", "b", 2.0)
    >>> s.values
    {'R': 2.0}
    >>> s.values["R"] = -5
    Traceback (most recent call last):
    ...
    lineargraph.exceptions.ParameterError: System.values is read-only: use set_values(R=...), which checks the value
    """

    __slots__ = ("_data",)

    def __init__(self, data: Mapping[str, float]) -> None:
        self._data = data

    def __getitem__(self, key):
        return self._data[key]

    def __contains__(self, key):
        return key in self._data  # (one lookup, not Mapping's __getitem__ and except)

    def get(self, key: str, default: Any = None) -> Any:
        return self._data.get(key, default)

    def __iter__(self):
        return iter(self._data)

    def __len__(self):
        return len(self._data)

    def __repr__(self):
        return repr(self._data)

    def _read_only(self, key: object = None, *args: Any, **kwargs: Any) -> NoReturn:
        name = key if isinstance(key, str) else "name"
        raise ParameterError(f"System.values is read-only: use set_values({name}=...), "
                             "which checks the value")

    __setitem__ = __delitem__ = pop = popitem = setdefault = _read_only

    def update(self, *args: Any, **kwargs: Any) -> NoReturn:
        self._read_only(next(iter(kwargs), None))

    def clear(self) -> NoReturn:
        self._read_only()


def _one_port(kind: str) -> Callable[..., None]:
    """The DSL method of the one-port element kind ``kind`` (``System.resistor`` ...)."""
    k = KINDS[kind]

    def method(self: System, name: str, n1: Node, n2: Node | None = None,
               value: Value | None = None, *, symbol: str | None = None,
               **kwargs: Any) -> None:
        check_kwargs(method, kwargs)
        self.add(kind, name, n1, n2, value, symbol=symbol)

    method.__name__ = kind
    method.__qualname__ = f"System.{kind}"
    unit = k.param_unit
    method.__doc__ = f"""Add {kind_phrase(kind)} ({k.etype.name}-type, {k.domain}): {k.description}.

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


def _nonlinear_storage(method_name: str, etype: str, domain: str, keyword: str,
                       example: str) -> Callable[..., None]:
    """The DSL alias ``method_name`` of :meth:`System.nonlinear_storage` for
    one domain and energy type, its law given as the keyword ``keyword``
    (``System.nonlinear_spring(..., force=...)`` ...)."""
    prefix, what, unit = ENERGY_VARIABLES[(domain, etype)]
    d = DOMAINS[domain]
    gives = d.across if etype == "A" else d.through

    def method(self: System, name: str, n1: Node, n2: Node | None = None, *,
               state: str | None = None, values: Mapping[str, Value] | None = None,
               **kwargs: Any) -> None:
        law = kwargs.pop(keyword, None)
        check_kwargs(method, kwargs)
        if law is None:
            raise ElementError(f"element {name!r}: {method_name} needs {keyword}=, its law")
        self.nonlinear_storage(name, n1, n2, type=etype, law=law, domain=domain, state=state,
                               values=values)

    method.__name__ = method_name
    method.__qualname__ = f"System.{method_name}"
    method.__doc__ = f"""Add a nonlinear {method_name[10:].replace('_', ' ')} ({etype}-type, {domain}):
    its state is its {what} ``{prefix}_name`` ({unit}), and ``{keyword}=`` gives its {gives}
    as a function of it (written in ``{prefix}`` or the state's name); see
    :meth:`nonlinear_storage`.

    Parameters
    ----------
    name : str
        Element name and branch key.
    n1, n2 : str
        Nodes; ``n2`` defaults to ``{d.ground}``.
    {keyword} : str or sympy expression
        The law, e.g. ``"{example}"``.
    state : str, optional
        The state's name (default ``{prefix}_name``).
    values : dict, optional
        Values of the law's parameters by name.

    Examples
    --------
    >>> import lineargraph as lg
    >>> s = lg.System()
    >>> s.{method_name}("X", "n1", "{d.ground}", {keyword}="{example}")
    >>> s.elements["X"].state, s.elements["X"].kind.name
    ('{prefix}_X', 'nonlinear_{etype}')
    """
    return method


def _typed_source(method_name: str, kind: str, domain: str) -> Callable[..., None]:
    """The DSL method ``method_name`` of a source of one domain (``System.voltage_source`` ...)."""
    def method(self: System, name: str, n1: Node, n2: Node | None = None,
               value: Value | None = None, **kwargs: Any) -> None:
        check_kwargs(method, kwargs)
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
    >>> s = lg.System(); s.{method_name}('u', 'n')
    >>> s.branch('u')[2]['domain']
    '{domain}'
    """
    method.__name__ = method_name
    method.__qualname__ = f"System.{method_name}"
    return method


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

    def __init__(self, name: str = "system") -> None:
        if not isinstance(name, str):
            raise ElementError(f"system name must be a string, got {name!r}")
        # the storage (issue 14: no networkx graph kept; `graph` builds one from these
        # when first read, sharing the branches' attribute dicts): graph attributes
        # (name, units, ports, groups, tracked), node -> its domain (a name, None
        # when not known yet, False for a node without the attribute) in the order
        # the nodes came, element name -> its branch keys in declaration order,
        # branch key -> its two nodes and branch key -> its attribute dict
        self._meta: dict[str, Any] = {"name": name}
        self._nodes: dict[Node, str | None | bool] = {}
        self._branch_keys: dict[str, tuple[str, ...]] = {}
        self._ends: dict[str, tuple[Node, Node]] = {}
        self._edata: dict[str, dict[str, Any]] = {}
        self._graph: nx.MultiDiGraph | None = None
        # the node dicts of the last view built (kept across rebuilds, see _built_graph)
        self._node_attrs: dict[Node, dict[str, Any]] | None = None
        # the name index (kept by _register, remove, set_values, set_friction): every
        # name the model uses -> its holders, parameter symbols apart (they may be
        # shared), and element -> (kind, its claims ((name, role, phrase), ...)); see
        # _check_claims.  A holder entry is the owner's name when one element holds the
        # name (nearly always: no per-name container), else a dict of the owners in
        # the order they came (values unused); an owner's roles and phrases for a name
        # are read from its claims (_hold, _release, _holders, _roles)
        self._names: dict[str, str | dict[str, None]] = {}
        self._params: dict[str, str | dict[str, None]] = {}
        # (claims stored flat: (kind, name1, role1, phrase1, name2, ...), see _claimed)
        self._claims: dict[str, tuple[str, ...]] = {}
        self._values: dict[str, float] = {}
        self.grounds: set[Node] = set()
        self.keep_in_tree: list[str] = []
        self.keep_in_links: list[str] = []
        self._cache: dict[Any, Any] = {}

    # ------------------------------------------------------------------ basics
    @property
    def name(self) -> str:
        return self._meta.get("name", "system")

    @property
    def graph(self) -> nx.MultiDiGraph:
        """The system as a networkx ``MultiDiGraph``: one keyed edge per
        branch (``u -> v``, key the branch name) holding the element's data,
        nodes with their ``domain``, graph attributes ``name`` and (if
        declared) ``units``, ``ports``, ``groups``, ``tracked``.  Built from
        the system's storage when first read and kept until a declaration or
        removal changes the structure; its attribute dicts are the system's
        own, so an attribute written through it is written to the system.
        It is frozen (:func:`networkx.freeze`): a node or edge added or
        removed through it would not be the system's, so that raises;
        change the structure through the DSL.

        >>> import lineargraph as lg
        >>> s = lg.System(); s.resistor("R", "a", "b")
        >>> list(s.graph.edges(keys=True)), s.graph.nodes["a"]["domain"]
        ([('a', 'b', 'R')], 'electrical')
        """
        g = self._graph
        if g is None:
            g = self._graph = self._built_graph()
        return g

    def _built_graph(self):
        """The networkx graph of the storage, as the DSL's calls on a kept
        graph would have left it: nodes in the order they came, edges in
        declaration order, the same attribute dicts."""
        g = nx.MultiDiGraph()
        g.graph = self._meta
        succ = {n: {} for n in self._nodes}
        pred = {n: {} for n in self._nodes}
        edata = self._edata
        for k, (u, v) in self._ends.items():
            keydict = succ[u].get(v)
            if keydict is None:
                keydict = succ[u][v] = pred[v][u] = {}
            keydict[k] = edata[k]
        # a node's dict of an earlier view is kept (what was written to it through
        # that view is the system's), with the stored domain
        prev = getattr(self, "_node_attrs", None) or {}
        nodes = {}
        for n, d in self._nodes.items():
            a = prev.get(n)
            if a is None:
                a = {} if d is False else {"domain": d}
            elif d is False:
                a.pop("domain", None)
            else:
                a["domain"] = d
            nodes[n] = a
        g._node = self._node_attrs = nodes
        g._succ = g._adj = succ
        g._pred = pred
        return nx.freeze(g)

    def __getstate__(self):
        # the storage only: the networkx view and the derived results (which hold
        # read-only mappings pickle cannot write) are made again when read
        state = dict(vars(self))
        state["_graph"] = None
        state["_cache"] = {}
        state["_node_attrs"] = self._node_extras()
        return state

    def _node_extras(self):
        """Copies of the node dicts of the networkx view that hold more than
        the node's domain (attributes written through the view), by node;
        None when there is none."""
        out = {n: dict(a) for n, a in (getattr(self, "_node_attrs", None) or {}).items()
               if n in self._nodes and any(k != "domain" for k in a)}
        return out or None

    def _add_node(self, node, domain=False):
        """Add ``node`` (of ``domain``: a name, None, or False for no domain
        attribute) if it is not a node yet."""
        if node not in self._nodes:
            self._nodes[node] = domain
            self._graph = None

    def _set_node_domain(self, node, domain):
        """Give the node ``node`` the domain ``domain`` (a name or None), in
        the storage and in the networkx view if one was read."""
        self._nodes[node] = domain
        if self._graph is not None:
            self._graph._node[node]["domain"] = domain

    def _drop_unused_nodes(self, nodes, keep=()):
        """Remove those of ``nodes`` no branch touches, but reference nodes
        and ``keep``."""
        used = {n for ends in self._ends.values() for n in ends}
        for n in [n for n in nodes if n in self._nodes and n not in used
                  and n not in self.grounds and n not in keep]:
            del self._nodes[n]
            self._graph = None

    @property
    def values(self) -> ParameterValues:
        """The numeric values of parameters and inputs by symbol name: a
        read-only :class:`ParameterValues` view (change them with
        :meth:`set_values`)."""
        return ParameterValues(self._values)

    @values.setter
    def values(self, new: Any) -> None:
        raise ParameterError("System.values is read-only: use set_values(...), which checks "
                             "the values")

    @property
    def elements(self) -> Mapping[str, Element]:
        """The declared elements, in declaration order: a read-only mapping
        name -> :class:`~lineargraph.core.elements.Element`, derived from the
        graph.

        >>> import lineargraph as lg
        >>> s = lg.System(); s.piston("pst", ("v", "gnd_t"), ("p", "gnd_f"), "A")
        >>> el = s.elements["pst"]; el.kind.name, el.param, el.area
        ('piston', 1/A, A)
        """
        return self.cached("elements", lambda: _ElementView(self))

    def _element(self, name, keys):
        d = self._edge(keys[0])
        expr = (lambda f: None if d.get(f) is None else _parsed(d[f]))
        law = (d["law"], expr("law_expr")) if d.get("law") is not None else None
        fr = d.get("friction")
        return Element(name, KINDS[d["kind"]], keys, param=expr("param"), value=expr("value"),
                       law=law, area=expr("area"),
                       friction=None if fr is None else Friction.from_fields(name, **fr),
                       state=d.get("state"), modulated=bool(d.get("modulated")))

    @property
    def branches(self) -> list[str]:
        """Branch keys in declaration order."""
        return [b for keys in self._branch_keys.values() for b in keys]

    @checked_arguments
    def branch(self, key: str) -> tuple[Node, Node, dict[str, Any]]:
        """The edge ``(n1, n2, attrs)`` of branch ``key``.

        Parameters
        ----------
        key : str
            Branch name.

        Examples
        --------
        >>> import lineargraph as lg
        >>> s = lg.System(); s.resistor("R", "a", "b")
        >>> s.branch("R")[:2], s.branch("R")[2]["kind"]
        (('a', 'b'), 'resistor')
        """
        ends = self._ends.get(key) if isinstance(key, str) else None
        if ends is None:
            raise ElementError(f"no branch named {key!r}; branches: {', '.join(self.branches)}")
        u, v = ends
        return (u, v, self._edata[key])

    def __repr__(self):
        return (f"<System {self.name!r}: {len(self._branch_keys)} elements, "
                f"{len(self._ends)} branches, {len(self._nodes)} nodes>")

    def _edge(self, key: str) -> dict[str, Any]:
        """The attributes of the branch ``key`` (a known branch)."""
        return self._edata[key]

    def _first_data(self):
        """The stored data of every element (its first branch), in
        declaration order (the graph's own dicts, listed once per change)."""
        return self.cached("first_data", lambda: [self._edge(keys[0])
                                                  for keys in self._branch_keys.values()])

    def _changed(self):
        self._cache.clear()

    @checked_arguments
    def copy(self) -> System:
        """An independent copy of the system (the same graph, values,
        reference nodes, tree requests and declared units), made in time
        linear in its size.

        >>> import lineargraph as lg
        >>> s = lg.System(); s.voltage_source("Vs", "a"); s.set_values(Vs="sin(t)")
        >>> s.copy().elements["Vs"].value
        sin(t)
        """
        new = System.__new__(System)
        new._meta = dict(self._meta)  # every node, edge and graph attribute dict copied
        new._nodes = dict(self._nodes)
        new._edata = {k: dict(d) for k, d in self._edata.items()}
        for d in new._edata.values():
            if d.get("friction") is not None:
                d["friction"] = dict(d["friction"])
        new._graph = None
        new._node_attrs = self._node_extras()
        for attr in ("units", "ports", "tracked"):
            if attr in new._meta:
                new._meta[attr] = dict(new._meta[attr])
        if "groups" in new._meta:
            new._meta["groups"] = _groups_copy(new._meta["groups"])
        new._branch_keys = dict(self._branch_keys)
        new._ends = dict(self._ends)
        new._names = {k: v if isinstance(v, str) else dict(v) for k, v in self._names.items()}
        new._params = {k: v if isinstance(v, str) else dict(v) for k, v in self._params.items()}
        new._claims = dict(self._claims)
        new._values = dict(self._values)
        new.grounds = set(self.grounds)
        new.keep_in_tree = list(self.keep_in_tree)
        new.keep_in_links = list(self.keep_in_links)
        new._cache = {}
        return new

    # ----------------------------------------------------------- low level add
    def _ground(self, domain, element):
        if domain is None:
            raise TopologyError(
                f"element {element!r}: cannot default the second node to a reference node "
                "because the domain is unknown; give both nodes or domain="
            )
        return domain.ground

    def _node_domain(self, node):
        d = self._nodes.get(node) or None  # (False: no domain attribute)
        if d is None:
            g = domain_of_ground(node)
            return g.name if g else None
        return d

    def _claim(self, node, domain, element):
        """Give ``node`` the domain ``domain`` (or check it has it)."""
        if domain is None:
            self._add_node(node, domain=self._node_domain(node))
            return
        have = self._node_domain(node)
        if have is not None and have != domain.name:
            raise TopologyError(
                f"element {element!r} ({domain.name}) is joined to node {node!r}, "
                f"which belongs to the {have} domain"
            )
        self._add_node(node)
        self._set_node_domain(node, domain.name)

    def _infer_domain(self, nodes, domain, element):
        if domain is not None:
            return _domain(domain, element)
        found = {self._node_domain(n) for n in nodes} - {None}
        if len(found) > 1:
            raise TopologyError(
                f"element {element!r} joins nodes of different domains: "
                + ", ".join(f"{n!r} ({self._node_domain(n)})" for n in nodes)
            )
        return DOMAINS[found.pop()] if found else None

    def _set_value(self, symbol, value, element, positive=True):
        """Set the value of parameter ``symbol`` declared by ``element``
        (None: leave it), refusing a value other than the one the symbol
        already has from another element that shares it (a shared parameter
        has one value; before, the last declaration silently changed it for
        every element)."""
        if value is None:
            return
        key = str(symbol)
        keys = self._branch_keys.get(key)
        if (keys is not None and key != element
                and KINDS[self._edata[keys[0]]["kind"]].etype.is_source):
            # an input's signal is its source's value, not a parameter value
            raise ParameterError(
                f"element {element!r}: value= would give {key} a parameter value, but {key} is "
                f"the input of source {key!r}: give the source its value (set_values({key}=...))")
        v = self._checked_value(symbol, value, element, positive)
        self._refuse_second_value(key, v, element)
        self._values[key] = v

    def _sharer(self, key, element=None):
        """Another element than ``element`` that uses the symbol ``key``: as
        its parameter (``_params``) or otherwise (``_names``: a modulated
        two-port's modulus, a storage law's symbol, a source's input);
        None when there is none."""
        for index in (self._params, self._names):
            other = next((h for h in _holders(index.get(key)) if h != element), None)
            if other is not None:
                return other
        return None

    def _refuse_second_value(self, key, v, element, instead=None):
        """A :class:`ParameterError` when the symbol ``key``, which
        ``element`` (None: a subsystem being included) gives the value
        ``v``, already has another value from another element sharing it (a
        shared parameter has one value); ``instead``: what to do, in the
        message."""
        old = self._values.get(key)
        if old is not None and old != v:
            other = self._sharer(key, element)
            if other is not None:
                where = (f"element {element!r}: parameter {key} is shared with {other!r}"
                         if element is not None else
                         f"parameter {key} is shared with element {other!r}")
                instead = instead or (f"give it once, or change it for every element with "
                                      f"set_values({key}=...)")
                raise ParameterError(f"{where}, whose value is {old:g}, not {v:g}: a shared "
                                     f"parameter has one value ({instead})")

    def _check_shared_dimension(self, symbol, element):
        """Refuse a parameter symbol ``symbol`` that ``element`` shares with
        another element whose kind gives it another dimension (a resistance
        and a capacitance called ``C``): a :class:`UnitError` naming both.
        Compared with one other holder (the others agree with it), and only
        where both elements' parameter is the symbol itself and both
        dimensions are fixed by the kinds."""
        key = str(symbol)
        other = next((h for h in _holders(self._params.get(key)) if h != element), None)
        if other is None or self._edata[self._branch_keys[other][0]].get("param") != key \
                or self._edata[self._branch_keys[element][0]].get("param") != key:
            return
        mine, theirs = parameter_dimension(self, element), parameter_dimension(self, other)
        if mine is not None and theirs is not None and mine != theirs:
            raise UnitError(
                f"element {element!r}: its parameter {key} must be {mine}, but {key} is also the "
                f"parameter of {other!r}, where it must be {theirs}: one symbol cannot have two "
                f"dimensions (give one of them another symbol=)")

    def _checked_value(self, symbol, value, element, positive):
        """``value`` of parameter ``symbol`` of ``element`` as a checked
        float (a string with a unit converted to SI)."""
        if isinstance(value, str):
            expected = parameter_unit(self, element) if element in self._branch_keys else None
            value = to_si(value, element=element, expected=expected)
        value = _finite(value, symbol, f"element {element!r}" if element is not None
                        else f"parameter {symbol!r}")
        return checked_range(symbol, value, element, "positive" if positive else "nonzero")

    def _register(self, name, kind, edges, data):
        """Add element ``name`` of kind ``kind``: ``edges`` is a list of
        ``(u, v, key, domain)``, one per branch in port order; ``data`` its
        element data (stored on the first branch)."""
        try:
            if name in self._branch_keys:
                raise ElementError(f"duplicate element name {name!r}")
            for _, _, b, _ in edges:
                if b in self._ends or b in self._branch_keys:
                    raise ElementError(f"element {name!r}: branch name {b!r} is already used")
            claims = _claims(name, kind, [(key, dom) for _, _, key, dom in edges], data)
            self._check_claims(name, kind, claims)
        except LineargraphError:
            # the nodes this declaration claimed and no branch touches go again
            self._drop_unused_nodes([n for u, v, _, _ in edges for n in (u, v)])
            raise
        self._set_claims(name, kind, claims)
        order = len(self._branch_keys)
        etype = KINDS[kind].etype.value
        two_port = len(edges) == 2
        for i, (u, v, key, dom) in enumerate(edges):
            attrs = dict(element=name, kind=kind, domain=dom, etype=etype,
                         port=i + 1 if two_port else 0, order=order)
            if i == 0:
                attrs.update({f: x for f, x in data.items() if x is not None})
            self._add_node(u)
            self._add_node(v)
            self._edata[key] = attrs
            self._ends[key] = (u, v)
        self._branch_keys[name] = tuple(e[2] for e in edges)
        self._graph = None
        self._changed()


    def _check_claims(self, owner, kind, claims):
        """Refuse the claims ``((name, role, phrase), ...)`` of element
        ``owner`` (of kind ``kind``) that clash with the claims of the other
        elements (its own old claims are replaced) or with each other: an
        :class:`ElementError` naming both owners.  Every name a model uses
        has one owner and one role, but a parameter symbol may be shared by
        several elements, and an element's name may be a parameter symbol
        if it is also one of that element's own parameters.  The cost is
        proportional to the number of claims, however many elements share
        a parameter."""
        mine = {}
        for name, role, phrase in claims:
            mine.setdefault(name, []).append((role, phrase))
        for name, new in mine.items():
            if len(new) == 1 and name not in self._names and name not in self._params:
                continue  # one claim and no other holder: nothing to clash with
            new.sort(key=lambda c: c[0] == "name")  # report the symbol before the name
            sharing = _holders(self._params.get(name))
            others = [(o, r) for o in _holders(self._names.get(name)) if o != owner
                      for r in self._roles(o, name, False)]
            # the index holds compatible claims: one representative parameter holder will do
            rep = next((o for o in sharing if o != owner), None)
            if rep is not None:
                others.append((rep, self._roles(rep, name, True)[0]))
            others.sort(key=lambda c: c[1][0] == "name")
            entries = [(owner, r) for r in new] + others
            params = {o for o, (role, _) in entries if role == "parameter"} | {
                o for o, _ in others if o in sharing}
            for i, (o1, (r1, p1)) in enumerate(entries[:len(new)]):
                for o2, (r2, p2) in entries[i + 1:]:
                    if _shareable(r1, o1, r2, o2, params):
                        continue
                    here = f"{kind.replace('_', ' ')} {owner.lstrip('@')!r}: its {p1} {name}"
                    if o2 == owner:
                        raise ElementError(f"{here} is also its {p2}")
                    other = self._claims[o2][0].replace("_", " ")
                    raise ElementError(f"{here} is the {p2} of {other} {o2.lstrip('@')!r} (a "
                                       "name has one role in a model: rename one of them"
                                       f"{_clash_hint(r1, r2)})")

    def _set_claims(self, owner, kind, claims):
        """Replace the claims of element ``owner`` of kind ``kind`` in the
        name index (no claims: drop the element from it)."""
        for name, role, _ in _claimed(self._claims.pop(owner, ())):
            _release(self._params if role == "parameter" else self._names, name, owner)
        if claims:
            self._claims[owner] = (kind, *(x for c in claims for x in c))
            for name, role, _ in claims:
                _hold(self._params if role == "parameter" else self._names, name, owner)

    def _roles(self, owner, name, parameter):
        """The ``(role, phrase)`` claims of ``owner`` on ``name`` in the name
        index: its parameter claims (``parameter``), or the others."""
        return tuple((role, phrase) for n, role, phrase in _claimed(self._claims[owner])
                     if n == name and (role == "parameter") == parameter)

    def _reclaim(self, owner, **data):
        """Check and record the claims of element ``owner`` after a change
        of its data (``data`` overrides its stored element data); returns
        the checked claims for :meth:`_set_claims`."""
        keys = self._branch_keys[owner]
        edges = [self._edge(k) for k in keys]
        fields = {f: edges[0].get(f) for f in _DATA_FIELDS}
        fields.update(data)
        kind = fields.pop("kind", edges[0]["kind"])
        claims = _claims(owner, kind, [(k, d.get("domain")) for k, d in zip(keys, edges)],
                         fields)
        self._check_claims(owner, kind, claims)
        return kind, claims

    # ------------------------------------------------------------ one-ports
    def add(self, kind: str, name: str, n1: Node, n2: Node | None = None,
            value: Value | None = None, *, symbol: str | None = None,
            domain: str | None = None, **kwargs: Any) -> None:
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
        check_kwargs(self.add, kwargs)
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
        if domain is not None and _domain(domain, name) is not dom:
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
        self._register(name, kind, [(n1, n2, name, dom.name)], {"param": sym})
        try:
            self._check_shared_dimension(sym, name)
            self._set_value(sym, value, name)
        except Exception:
            self.remove(name)
            raise

    def _is_ground(self, node, dom):
        return node == dom.ground or node in self.grounds

    @checked_arguments
    def ground(self, node: Node, domain: str) -> None:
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
        node = _node(node, "ground")
        dom = _domain(domain, f"ground {node!r}")
        self._claim(node, dom, f"ground {node}")
        self.grounds.add(node)
        self._changed()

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
    nonlinear_spring = _nonlinear_storage("nonlinear_spring", "T", "translational", "force",
                                          "k1*x + k3*x**3")
    nonlinear_torsional_spring = _nonlinear_storage("nonlinear_torsional_spring", "T",
                                                    "rotational", "torque", "K*sin(theta)")
    nonlinear_inductor = _nonlinear_storage("nonlinear_inductor", "T", "electrical", "current",
                                            "I0*sinh(lambda_X/L0)")
    nonlinear_capacitor = _nonlinear_storage("nonlinear_capacitor", "A", "electrical",
                                             "voltage", "q/C0 + c3*q**3")
    nonlinear_tank = _nonlinear_storage("nonlinear_tank", "A", "fluid", "pressure",
                                        "rho*g*h0*(V/V0)**(1/3)")

    def nonlinear(self, name: str, n1: Node, n2: Node | None = None, *,
                  domain: str | None = None, through: Value | None = None,
                  across: Value | None = None, values: Mapping[str, Value] | None = None,
                  **kwargs: Any) -> None:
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
        check_kwargs(self.nonlinear, kwargs)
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
        other = sp.Symbol("f" if which == "through" else "a")
        if other in expr.free_symbols:
            raise ElementError(f"element {name!r}: a {which}= law is a function of "
                               f"{'a' if which == 'through' else 'f'}; {other} is the "
                               f"{'through' if which == 'through' else 'across'} variable it "
                               "gives, not a parameter")
        text = _stored(expr, name, "law")
        if dom is not None:
            self._claim(n1, dom, name)
            self._claim(n2, dom, name)
        self._register(name, "nonlinear", [(n1, n2, name, dom.name if dom else None)],
                       {"law": which, "law_expr": text})
        self._law_values(name, values)

    def _law_values(self, name, values):
        """Set the values of element ``name``'s law parameters (``values``,
        name to value), each checked, or remove the element again."""
        try:
            checked = {k: self._checked_value(k, v, name, False)
                       for k, v in (values or {}).items() if v is not None}
            for k, v in checked.items():  # a symbol shared with another element: one value
                self._refuse_second_value(k, v, name)
        except Exception:
            self.remove(name)
            raise
        self._values.update(checked)

    def nonlinear_storage(self, name: str, n1: Node, n2: Node | None = None, *,
                          type: str, law: Value, domain: str | None = None,
                          state: str | None = None, var: str | None = None,
                          values: Mapping[str, Value] | None = None, **kwargs: Any) -> None:
        """Add a nonlinear storage element: its energy variable is its state.

        An A-type element (``type="A"``) stores the integral of its through
        variable, ``e = integral of f`` (charge, momentum, volume, heat),
        and ``law`` gives its across variable ``a = phi(e)``; a T-type
        element stores the integral of its across variable, ``e = integral
        of a`` (flux linkage, displacement, angle, pressure momentum), and
        ``law`` gives its through variable ``f = phi(e)``.  The normal tree
        treats it as a linear storage element of its type; as dependent
        storage its law must have a unique inverse (else a
        :class:`~lineargraph.exceptions.ModelError` naming it).

        Parameters
        ----------
        name : str
            Element name and branch key.
        n1, n2 : str
            Nodes; ``n2`` defaults to the domain's reference node (an A-type
            element other than electrical connects to it).
        type : {"A", "T"}
            Its energy type.
        law : str or sympy expression
            ``phi``, written in ``var`` (or the state's name); its other
            symbols are parameters, inputs or states (:meth:`state_names`).
        domain : str, optional
            The domain (default: inferred from the nodes).
        state : str, optional
            The state's name (default ``prefix_name``, the prefix of
            :data:`lineargraph.core.elements.ENERGY_VARIABLES`: ``q_C``,
            ``p_m``, ``V_tank``, ``lambda_L``, ``x_k``, ``theta_k`` ...).
        var : str, optional
            The symbol ``law`` writes the energy variable as (default: that
            prefix, e.g. ``x``; ``lambda`` being a Python keyword, an
            inductor's law is written in its state's name or another ``var``).
        values : dict, optional
            Values of the law's parameters by name.

        Examples
        --------
        A tank whose pressure grows with the square of its volume:

        >>> import lineargraph as lg
        >>> s = lg.System(); s.flow_source("Qs", "p")
        >>> s.nonlinear_storage("tank", "p", type="A", law="c*V**2")
        >>> [str(e) for e in s.equations().elemental]
        ['dV_tank/dt = Q_tank', 'P_tank = V_tank**2*c']
        >>> s.state_model().rhs
        (Qs,)
        """
        check_kwargs(self.nonlinear_storage, kwargs)
        _check_name(name)
        if type not in ("A", "T"):
            raise ElementError(f"element {name!r}: type= must be 'A' or 'T', got {type!r}")
        n1 = _node(n1, name)
        dom = self._infer_domain([n1] + ([] if n2 is None else [_node(n2, name)]), domain, name)
        if dom is None:
            raise ElementError(f"element {name!r}: the domain of nonlinear storage must be "
                               "known (its state is named by it): pass domain=")
        if type == "T" and dom.name == "thermal":
            raise ElementError(f"element {name!r}: the thermal domain has no T-type storage")
        n2 = dom.ground if n2 is None else _node(n2, name)
        if n1 == n2:
            raise TopologyError(f"element {name!r} joins node {n1!r} to itself")
        if type == "A" and dom.name != "electrical" and not self._is_ground(n2, dom):
            raise TopologyError(
                f"element {name!r}: an A-type {dom.name} storage element connects its node to "
                f"the reference node ({dom.ground!r}, or one declared with System.ground); "
                f"got {n2!r}")
        prefix, what, _ = ENERGY_VARIABLES[(dom.name, type)]
        state = f"{prefix}_{name}" if state is None else state
        _check_name(state, "state")
        var = prefix if var is None else var
        if not isinstance(var, str) or not IDENTIFIER.match(var):
            raise ElementError(f"element {name!r}: var= must be a symbol name, got {var!r}")
        expr = to_expr(law, f"element {name!r} law")
        if expr is None:
            raise ElementError(f"element {name!r}: law= is required")
        expr = expr.xreplace({sp.Symbol(var): sp.Symbol(state)})
        if sp.Symbol("t") in expr.free_symbols:
            raise ElementError(f"element {name!r}: a storage law must not depend on time t")
        if sp.Symbol(state) not in expr.free_symbols:
            raise ElementError(f"element {name!r}: the law {expr} does not depend on the "
                               f"{what} {var} (or {state}), the element's energy variable")
        text = _stored(expr, name, "law")
        self._claim(n1, dom, name)
        self._claim(n2, dom, name)
        self._register(name, f"nonlinear_{type}", [(n1, n2, name, dom.name)],
                       {"law": "storage", "law_expr": text, "state": state})
        self._law_values(name, values)

    # -------------------------------------------------------------- sources
    def _source(self, kind, name, n1, n2, value, domain, into, data=None):
        _check_name(name)
        n1 = _node(n1, name)
        nodes = [n1] if n2 is None else [n1, _node(n2, name)]
        dom = self._infer_domain(nodes, domain, name)
        allowed = KINDS[kind].domains
        if allowed is not None and (dom is None or dom.name not in allowed):
            raise ElementError(
                f"element {name!r}: a {kind} element must be in the {' or '.join(allowed)} "
                + (f"domain, not {dom.name}" if dom else
                   f"domain; node {n1!r} is of unknown domain (declare a mass or inertia on it "
                   "first, or pass domain=)"))
        if n2 is None:
            g = self._ground(dom, name)
            u, v = (g, n1) if into else (n1, g)
        else:
            u, v = n1, _node(n2, name)
        if u == v:
            raise TopologyError(f"element {name!r} joins node {u!r} to itself")
        expr = to_expr(value, f"source {name!r} value")  # parameters in it stay symbolic
        text = None if expr is None else _stored(expr, name, "value")
        self._claim(u, dom, name)
        self._claim(v, dom, name)
        self._register(name, kind, [(u, v, name, dom.name if dom else None)],
                       dict(data or {}, value=text))

    def across_source(self, name: str, n1: Node, n2: Node | None = None,
                      value: Value | None = None, *, domain: str | None = None,
                      **kwargs: Any) -> None:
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
        check_kwargs(self.across_source, kwargs)
        self._source("across_source", name, n1, n2, value, domain, into=False)

    def through_source(self, name: str, n1: Node, n2: Node | None = None,
                       value: Value | None = None, *, domain: str | None = None,
                       **kwargs: Any) -> None:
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
        check_kwargs(self.through_source, kwargs)
        self._source("through_source", name, n1, n2, value, domain, into=True)

    def friction(self, name: str, n1: Node, n2: Node | None = None, value: Value | None = None,
                 *, Fs: float | None = None, Bv: float = 0.0, vs: float | None = None,
                 smooth: float | None = None, domain: str | None = None,
                 **kwargs: Any) -> None:
        """Add a friction element: a through source taking the friction force
        from ``n1`` (translational or rotational), with Coulomb level ``value``
        and the :class:`~lineargraph.core.elements.Friction` data ``Fs``,
        ``Bv``, ``vs``, ``smooth``.  The state model treats it as a through
        source (its input ``name`` is the Coulomb force);
        :func:`lineargraph.sim.driver.simulate` simulates the stick/slip (see
        :mod:`lineargraph.sim.friction`, whose ``attach`` calls this).

        Parameters
        ----------
        name : str
        n1, n2 : str
            The moving node and the surface it rubs on (default: the
            domain's reference node); the branch runs ``n1 -> n2``.
        value : float or str, optional
            Coulomb level ``Fc`` (N, or N*m), a number >= 0 or a symbol.
        Fs, Bv, vs, smooth : float, optional
            Static limit (``Fs >= Fc``, default ``Fc``), viscous
            coefficient, Stribeck velocity, tanh smoothing scale.
        domain : str, optional

        Examples
        --------
        >>> import lineargraph as lg
        >>> s = lg.System(); s.mass("m", "v", value=1.0)
        >>> s.friction("Ffr", "v", value=2.0, Fs=3.0)
        >>> s.branch("Ffr")[:2], s.elements["Ffr"].friction.static
        (('v', 'gnd_t'), 3.0)
        """
        check_kwargs(self.friction, kwargs)
        if isinstance(value, numbers.Real):
            value = friction_number(name, "Fc", value)
        data = Friction.from_fields(name, Fs=Fs, Bv=Bv, vs=vs, smooth=smooth)
        self._source("friction", name, n1, n2, value, domain, into=False,
                     data={"friction": data.as_fields()})
        try:
            self._check_static_limit(name)
        except Exception:
            self.remove(name)
            raise

    def set_friction(self, name: str, *, Fs: float | None = None, Bv: float = 0.0,
                     vs: float | None = None, smooth: float | None = None,
                     **kwargs: Any) -> None:
        """Make the through source ``name`` (translational or rotational) a
        friction element whose Coulomb level is its value, or give a
        friction element new data (see :meth:`friction`).

        Parameters
        ----------
        name : str
            A through source (or friction element) of the system, on a
            translational or rotational branch.
        Fs : float, optional
            Static limit, ``Fs >= Fc`` (default: the Coulomb level ``Fc``).
        Bv : float, optional
            Viscous coefficient (default 0).
        vs : float, optional
            Stribeck velocity (default: no Stribeck effect).
        smooth : float, optional
            Velocity scale of a tanh-smoothed friction law (default: the
            hybrid stick/slip simulation).
        **kwargs
            Rejected: an unknown keyword is an :class:`ArgumentError`.

        Raises
        ------
        ElementError
            When ``name`` is not a through source of the system or its
            branch is not mechanical.
        ParameterError
            For a bad friction value (``Fs`` below the Coulomb level, a
            negative coefficient); the element is left unchanged.

        Examples
        --------
        >>> import lineargraph as lg
        >>> s = lg.System(); s.mass("m", "v", value=1.0); s.through_source("Fc", "v", "gnd_t", 2.0)
        >>> s.set_friction("Fc", Fs=2.5); s.elements["Fc"].kind.name
        'friction'
        """
        check_kwargs(self.set_friction, kwargs)
        el = self.elements.get(name)
        if el is None or el.etype is not EnergyType.THROUGH_SOURCE:
            raise ElementError(f"friction: {name!r} is not a through source of the system")
        d = self.branch(name)[2]
        allowed = KINDS["friction"].domains
        if d["domain"] not in allowed:
            raise ElementError(f"friction {name!r}: the branch must be mechanical "
                               f"({' or '.join(allowed)}), not {d['domain']}")
        data = Friction.from_fields(name, Fs=Fs, Bv=Bv, vs=vs, smooth=smooth)
        old = d["kind"], d.get("friction")
        d["kind"], d["friction"] = "friction", data.as_fields()
        self._changed()
        try:
            claims = self._reclaim(name)
            self._check_static_limit(name)
        except Exception:
            d["kind"], d["friction"] = old
            if old[1] is None:
                del d["friction"]
            self._changed()
            raise
        self._set_claims(name, *claims)

    @checked_arguments
    def coulomb_level(self, name: str) -> float | None:
        """The Coulomb level of friction element ``name``: its input value
        (:meth:`set_values`) or its numeric source value; None if neither.

        Parameters
        ----------
        name : str
            A friction element (or through source) of the system.

        Returns
        -------
        float or None

        Raises
        ------
        ElementError
            When the system has no element ``name``.

        Examples
        --------
        >>> import lineargraph as lg
        >>> s = lg.System(); s.mass("m", "v"); s.friction("Ffr", "v", value=2.0)
        >>> s.coulomb_level("Ffr")
        2.0
        """
        if name not in self._branch_keys:
            raise ElementError(f"no element named {name!r}{suggest(name, self._branch_keys)}")
        if name in self._values:
            return self._values[name]
        value = self.elements[name].value
        return float(value) if value is not None and value.is_number else None

    def _check_static_limit(self, name):
        fc = self.coulomb_level(name)
        if fc is not None:
            self.elements[name].friction.static_limit(name, fc)

    voltage_source = _typed_source("voltage_source", "across_source", "electrical")
    current_source = _typed_source("current_source", "through_source", "electrical")
    velocity_source = _typed_source("velocity_source", "across_source", "translational")
    force_source = _typed_source("force_source", "through_source", "translational")
    angular_velocity_source = _typed_source("angular_velocity_source", "across_source", "rotational")
    torque_source = _typed_source("torque_source", "through_source", "rotational")
    pressure_source = _typed_source("pressure_source", "across_source", "fluid")
    flow_source = _typed_source("flow_source", "through_source", "fluid")
    temperature_source = _typed_source("temperature_source", "across_source", "thermal")
    heat_source = _typed_source("heat_source", "through_source", "thermal")

    # ------------------------------------------------------------ two-ports
    def _two_port(self, kind, name, port1, port2, param, value, domains, data=None,
                  modulated=False):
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
        if not isinstance(modulated, bool):
            raise ElementError(f"element {name!r}: modulated= must be True or False")
        if modulated:
            data = dict(data or {}, modulated=True)
        text = _stored(expr, name, "parameter")
        if expr.is_number and expr.is_zero:  # also 0.0 (sympy: Float(0.0) != 0)
            raise ParameterError(f"element {name!r}: parameter {expr} must not be zero")
        branches = (f"{name}_1", f"{name}_2")
        edges = []
        for i, ((u, v), d) in enumerate(zip(ports, doms)):
            self._claim(u, d, name)
            self._claim(v, d, name)
            edges.append((u, v, branches[i], d.name if d else None))
        self._register(name, kind, edges, dict(data or {}, param=text))
        if expr.is_Symbol:
            try:
                self._check_shared_dimension(expr, name)
            except Exception:
                self.remove(name)
                raise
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

    def transformer(self, name: str, port1: Port, port2: Port, ratio: str | None = None, *,
                    value: Value | None = None, domains: Sequence[str] | None = None,
                    modulated: bool = False, **kwargs: Any) -> None:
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
        modulated : bool, optional
            True for a modulated transformer (MTF): ``ratio`` may then be an
            expression of states (:meth:`state_names`: tracked displacements,
            nonlinear storage states) and inputs, as well as parameters,
            and the two-port conserves power at every instant.  Without it
            a ratio naming a state is an :class:`ElementError`.

        Examples
        --------
        A pendulum's lever: the bob's vertical velocity is ``L*sin(theta)``
        times the pivot's angular velocity (see ``docs/howto/nonlinear.md``):

        >>> import lineargraph as lg
        >>> s = lg.System(); s.inertia("J", "w"); s.track("theta", of="J")
        >>> s.transformer("arm", ("y", "gnd_t"), ("w", "gnd_r"), "L*sin(theta)", modulated=True)
        >>> s.force_source("Fg", "y"); s.state_model().rhs[0]
        Fg*L*sin(theta)/J

        A DC motor, electrical port first: ``V = Kt*Omega``, ``T = -Kt*i``.

        >>> import lineargraph as lg
        >>> s = lg.System()
        >>> s.transformer("motor", ("c", "gnd_e"), ("w", "gnd_r"), "Kt")
        >>> s.elements["motor"].branches
        ('motor_1', 'motor_2')
        """
        check_kwargs(self.transformer, kwargs)
        self._two_port("transformer", name, port1, port2, ratio, value, domains,
                       modulated=modulated)

    def gyrator(self, name: str, port1: Port, port2: Port, modulus: str | None = None, *,
                value: Value | None = None, domains: Sequence[str] | None = None,
                modulated: bool = False, **kwargs: Any) -> None:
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
        modulated : bool, optional
            True for a modulated gyrator (MGY): ``modulus`` may then be an
            expression of states and inputs (see :meth:`transformer`).

        Examples
        --------
        >>> import lineargraph as lg
        >>> s = lg.System()
        >>> s.gyrator("gy", ("a", "gnd_e"), ("b", "gnd_e"), "G")
        >>> s.graph.edges["b", "gnd_e", "gy_2"]["etype"]
        'GY'
        """
        check_kwargs(self.gyrator, kwargs)
        self._two_port("gyrator", name, port1, port2, modulus, value, domains,
                       modulated=modulated)

    def piston(self, name: str, mech_port: Port, fluid_port: Port, area: str | None = None, *,
               value: Value | None = None, **kwargs: Any) -> None:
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
        check_kwargs(self.piston, kwargs)
        sym = area if area is not None else name
        if not isinstance(sym, str):
            raise ElementError(f"element {name!r}: area= must be a symbol name")
        _check_name(sym, "symbol")
        self._two_port("piston", name, mech_port, fluid_port, f"1/{sym}", None,
                       KINDS["piston"].domains, {"area": sym})
        if value is not None:
            try:
                self._set_value(sym, value, name, positive=True)
            except Exception:
                self.remove(name)
                raise

    # ------------------------------------------------------------- editing
    @checked_arguments
    def remove(self, name: str) -> None:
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
        if name not in self._branch_keys:
            raise ElementError(f"no element named {name!r}")
        used = [n for n, _, _ in _claimed(self._claims.get(name, ()))]
        self._set_claims(name, None, ())
        for n in used:  # a value of a symbol no element uses any more goes with it
            if n in self._values and self._sharer(n) is None:
                del self._values[n]
        groups = self._meta.get("groups", {})
        for label, g in list(groups.items()):
            if name in g["elements"]:
                g["elements"] = [e for e in g["elements"] if e != name]
                if not g["elements"]:
                    del groups[label]
        self._untrack_branches(self._branch_keys[name])
        for k in self._branch_keys.pop(name):
            self._ends.pop(k)
            del self._edata[k]
        self._graph = None
        # a port keeps its node
        self._drop_unused_nodes(list(self._nodes), keep=set(self._meta.get("ports", {}).values()))
        # re-number declaration order
        for i, keys in enumerate(self._branch_keys.values()):
            for k in keys:
                self._edge(k)["order"] = i
        self._changed()

    def set_values(self, values: Mapping[str, Value] | None = None, **kwargs: Value) -> None:
        """Set numeric values of parameters and of source inputs by symbol name.

        Every value is checked before any is set: a parameter must be a
        finite real number, positive for a linear one-port (and a piston's
        area), nonzero otherwise; an input a finite number (non-negative
        for a friction level) or an expression of ``t``.  The derived
        models (normal tree, state model, stuck/slip modes) are dropped.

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
        >>> s.set_values(R=-5)
        Traceback (most recent call last):
        ...
        lineargraph.exceptions.ParameterError: element 'R': parameter R must be positive, got -5.0
        """
        vals = dict(values or {}, **kwargs)
        owners = self._owners()
        known = self.parameter_names() | self.input_names()
        numbers_, signals = {}, {}
        for k, v in vals.items():
            if k not in known:
                if k in _RESERVED:
                    raise ParameterError(f"parameter name {k!r} is reserved: no element, symbol "
                                         f"or expression can use it{suggest(k, known)}")
                raise ParameterError(f"unknown parameter {k!r}{suggest(k, known)}")
            owner = owners.get(k)
            el = None if owner is None else self.elements[owner[0]]
            if el is not None and el.etype.is_source and el.name == k:
                if isinstance(v, str):
                    v = to_expr(v, f"input {k!r}")
                if isinstance(v, sp.Basic) and not v.is_number:
                    signals[k] = _stored(v, k, "input")
                    continue
                v = _finite(v, k, f"input {k!r}")
                if el.friction is not None:  # a friction level: Fc >= 0 and Fs >= Fc
                    el.friction.static_limit(k, friction_number(k, "Fc", v))
                numbers_[k] = v  # an input may be zero or negative
            elif v is not None:
                element, rule = _rule(k, owner)
                numbers_[k] = self._checked_value(k, v, element, rule == "positive")
        claims = {k: self._reclaim(k, value=text) for k, text in signals.items()}
        for k, text in signals.items():
            self._set_claims(k, *claims[k])
            self._edge(k)["value"] = text
            self._values.pop(k, None)
        self._values.update(numbers_)
        self._changed()

    def _owners(self):
        """Symbol name -> the first element (in declaration order) it
        belongs to, as ``(element name, its stored data)``: a source by its
        input name, any element by the symbols of its parameter or law (read
        from the stored strings: no element objects are made)."""
        return self._symbols()[0]

    def _symbols(self):
        """``(owners, parameter names, input names, state names)``: what
        :meth:`_owners`, :meth:`parameter_names`, :meth:`input_names` and
        :meth:`state_names` give, from one pass over the stored data (cached
        until the system changes)."""
        def build():
            owners, names, inputs, states = {}, set(), [], set(self.tracked)
            source = {}  # kind -> is a source (KINDS may gain kinds at run time)
            edata = self._edata
            for name, keys in self._branch_keys.items():
                d = edata[keys[0]]
                kind = d["kind"]
                src = source.get(kind)
                if src is None:
                    src = source[kind] = KINDS[kind].etype.is_source
                if src:
                    inputs.append(name)
                    owners.setdefault(name, (name, d))
                p = d.get("param")
                if p is not None:
                    syms = _symbol_names(p)
                    names.update(syms)
                    for sym in syms:
                        owners.setdefault(sym, (name, d))
                law = d.get("law")
                if law is not None:
                    syms = _symbol_names(d["law_expr"])
                    for sym in syms:
                        owners.setdefault(sym, (name, d))
                    names.update(set(syms) - _law_variables(law))
                if d.get("value") is not None:
                    names.update(set(_symbol_names(d["value"])) - {"t"})
                if d.get("state") is not None:
                    states.add(d["state"])
            inputs = frozenset(inputs)
            return owners, frozenset(names - inputs - states), inputs, frozenset(states)

        return self.cached("symbols", build)

    @checked_arguments
    def parameter_rules(self) -> Mapping[str, tuple[str | None, str]]:
        """The range of every parameter: name to ``(element, rule)``, the
        element owning it (or None) and ``"positive"`` (a linear one-port's
        value, a piston's area) or ``"nonzero"`` (every other parameter).
        :meth:`set_values` and every ``params=`` (through
        :func:`lineargraph.core.parameters.resolve_parameters`) check values
        against it.

        Returns
        -------
        mapping
            Read-only, name (str) to ``(element name or None, rule)``.

        Examples
        --------
        >>> import lineargraph as lg
        >>> s = lg.System(); s.voltage_source("Vs", "a"); s.resistor("R", "a", "b", 2.0)
        >>> s.transformer("T", ("b", "gnd_e"), ("c", "gnd_e"), "N")
        >>> dict(s.parameter_rules())
        {'R': ('R', 'positive'), 'N': ('T', 'nonzero')}
        """
        def build():
            owners = self._owners()
            rules = {}
            names = self.parameter_names()
            for k in [k for k in owners if k in names] + sorted(names - owners.keys()):
                rules[k] = _rule(k, owners.get(k))
            return MappingProxyType(rules)

        return self.cached("parameter_rules", build)

    @checked_arguments
    def owner_of(self, symbol: str) -> str | None:
        """The name of the element that owns parameter or input ``symbol``, or None.

        Parameters
        ----------
        symbol : str
            The name of a parameter or input symbol.

        Examples
        --------
        >>> import lineargraph as lg
        >>> s = lg.System(); s.voltage_source("Vs", "a"); s.resistor("R", "a", "gnd_e")
        >>> s.owner_of("R"), s.owner_of("L")
        ('R', None)
        """
        owner = self._owners().get(symbol)
        return None if owner is None else owner[0]

    @checked_arguments
    def parameter_names(self) -> set[str]:
        """Names of all parameter symbols (not inputs), as a set.

        >>> import lineargraph as lg
        >>> s = lg.System(); s.voltage_source("Vs", "a", value="V0*sin(w*t)")
        >>> s.piston("p", ("v", "gnd_t"), ("q", "gnd_f"), "A")
        >>> sorted(s.parameter_names())
        ['A', 'V0', 'w']
        """
        return set(self._symbols()[1])  # from the stored strings (no element objects)

    @checked_arguments
    def state_names(self) -> set[str]:
        """Names of the states declared by name: the tracked states
        (:meth:`track`) and the energy variables of the nonlinear storage
        elements (:meth:`nonlinear_storage`), as a set.  A modulus or a
        storage law may use them.

        >>> import lineargraph as lg
        >>> s = lg.System(); s.force_source("F", "v"); s.mass("m", "v")
        >>> s.nonlinear_spring("k", "v", force="k1*x**3"); s.track("x_m", of="m")
        >>> sorted(s.state_names())
        ['x_k', 'x_m']
        """
        return set(self._symbols()[3])

    @property
    def tracked(self) -> Mapping[str, str]:
        """The tracked states (:meth:`track`): a read-only mapping from the
        state's name to the branch whose across variable it integrates.

        >>> import lineargraph as lg
        >>> s = lg.System(); s.torque_source("Ts", "w"); s.inertia("J", "w")
        >>> s.track("theta_J", of="J"); dict(s.tracked)
        {'theta_J': 'J'}
        """
        return MappingProxyType(self._meta.get("tracked", {}))

    @checked_arguments
    def track(self, name: str, of: str) -> None:
        """Add the state ``name``, the integral of the across variable of
        element or branch ``of``: ``d name/dt = <its across variable>``
        (the displacement of a mass or spring, the angle of an inertia, the
        flux linkage of an inductor).  Outputs, nonlinear storage laws and
        the moduli of modulated two-ports may then use ``name``; its
        initial value is the integration constant (0 unless a simulation's
        ``x0`` gives another).

        Parameters
        ----------
        name : str
            The state's name; it must not be any other name of the model.
        of : str
            An element with one branch, or a branch key (``"T_1"`` for a
            two-port's port).

        Raises
        ------
        ElementError
            For an unknown element or branch, a two-port named by its
            element, a nonlinear T-type storage element (its state already
            is that integral) or a name that clashes (naming both owners).

        Examples
        --------
        >>> import lineargraph as lg
        >>> s = lg.System(); s.force_source("F", "v"); s.mass("m", "v")
        >>> s.track("x_m", of="m")
        >>> m = s.state_model(outputs=["x_m"]); m.states, m.rhs
        ((U_m, x_m), (F/m, U_m))
        """
        _check_name(name, "tracked state")
        if not isinstance(of, str) or (of not in self._branch_keys and of not in self._ends):
            raise ElementError(f"tracked state {name!r}: of={of!r} names no element or branch; "
                               f"branches: {', '.join(self.branches)}")
        branch = of
        if of in self._branch_keys:
            keys = self._branch_keys[of]
            if len(keys) != 1:
                raise ElementError(f"tracked state {name!r}: element {of!r} has two ports; name "
                                   f"one of its branches {keys[0]!r}, {keys[1]!r}")
            branch = keys[0]
        d = self._edge(branch)
        if d["kind"] == "nonlinear_T":
            raise ElementError(f"tracked state {name!r}: the state {d['state']} of nonlinear "
                               f"storage element {d['element']!r} already is the integral of "
                               "its across variable")
        if name in self._branch_keys or name in self.tracked:
            raise ElementError(f"tracked state {name!r}: the name is already "
                               + ("an element's" if name in self._branch_keys else "tracked"))
        owner = "@" + name
        claims = [(name, "state", "tracked state")]
        self._check_claims(owner, "tracked_state", claims)
        self._set_claims(owner, "tracked_state", claims)
        self._meta["tracked"] = dict(self.tracked, **{name: branch})
        self._changed()

    def _untrack_branches(self, keys):
        """Drop the tracked states of the branches ``keys`` (their element goes)."""
        tracked = dict(self.tracked)
        for x in [x for x, b in tracked.items() if b in keys]:
            self._set_claims("@" + x, None, ())
            del tracked[x]
        if tracked:
            self._meta["tracked"] = tracked
        else:
            self._meta.pop("tracked", None)

    @checked_arguments
    def input_names(self) -> set[str]:
        """Names of the inputs (one per source), as a set.

        >>> import lineargraph as lg
        >>> s = lg.System(); s.voltage_source("Vs", "a"); s.resistor("R", "a", "gnd_e")
        >>> s.input_names()
        {'Vs'}
        """
        return set(self._symbols()[2])

    # ----------------------------------------------------------- subsystems
    @checked_arguments
    def port(self, name: str, node: Node, *, domain: str | None = None) -> None:
        """Declare ``node`` an external node (a port) called ``name``: the
        node another system connects to when it includes this one
        (:meth:`include`).  A port's domain is its node's.

        Parameters
        ----------
        name : str
            The port's name (a namespace of its own: it may be a node's or
            an element's name).
        node : str
            A node of the system (or a new one, then with ``domain=``).
        domain : str, optional
            The node's domain, when its elements do not give it yet.

        Raises
        ------
        ElementError
            For a port name that is not valid or already declared.
        TopologyError
            For a node of another domain than ``domain``, or an unknown
            node without ``domain=``.

        Examples
        --------
        >>> import lineargraph as lg
        >>> s = lg.System("load"); s.inertia("J", "w")
        >>> s.port("shaft", "w"); s.port("case", "gnd_r")
        >>> dict(s.ports)
        {'shaft': ('w', 'rotational'), 'case': ('gnd_r', 'rotational')}
        """
        _check_name(name, "port")
        node = _node(node, f"port {name}")
        ports = self._meta.setdefault("ports", {})
        if name in ports:
            raise ElementError(f"port {name!r} is already declared (on node {ports[name]!r})")
        if domain is not None:
            self._claim(node, _domain(domain, f"port {name}"), f"port {name}")
        elif node not in self._nodes and domain_of_ground(node) is None:
            raise TopologyError(f"port {name!r}: node {node!r} is not a node of system "
                                f"{self.name!r}; declare its elements first or give domain=")
        elif node not in self._nodes:
            self._add_node(node, domain=domain_of_ground(node).name)
        ports[name] = node
        self._changed()

    @property
    def ports(self) -> Mapping[str, tuple[Node, str | None]]:
        """The declared ports (:meth:`port`): a read-only mapping port name
        -> ``(node, domain name)``, in declaration order."""
        return MappingProxyType({p: (n, self._node_domain(n))
                                 for p, n in self._meta.get("ports", {}).items()})

    @property
    def groups(self) -> Mapping[str, tuple[str, ...]]:
        """The inclusions (:meth:`include`): a read-only mapping group
        label -> the names of the elements that inclusion declared, in
        declaration order (an element removed since is left out).

        >>> import lineargraph as lg
        >>> motor = lg.components.dc_motor()
        >>> s = lg.System(); s.include(motor, "m1", connect={"shaft": "w"})
        >>> s.groups["m1"]
        ('m1_R', 'm1_L', 'm1_motor', 'm1_J', 'm1_B')
        """
        return MappingProxyType({label: tuple(g["elements"])
                                 for label, g in self._meta.get("groups", {}).items()})

    @checked_arguments
    def group_of(self, element: str) -> str | None:
        """The label of the inclusion that declared ``element``, or None
        (an element declared on this system directly).

        Parameters
        ----------
        element : str
            An element name.

        Examples
        --------
        >>> import lineargraph as lg
        >>> s = lg.System(); s.voltage_source("Vs", "a")
        >>> s.include(lg.components.dc_motor(), "m1", connect={"pos": "a", "shaft": "w"})
        >>> s.group_of("m1_R"), s.group_of("Vs")
        ('m1', None)
        """
        if element not in self._branch_keys:
            raise ElementError(f"no element named {element!r}{suggest(element, self._branch_keys)}")
        for label, g in self._meta.get("groups", {}).items():
            if element in g["elements"]:
                return label
        return None

    @checked_arguments
    def include(self, system: System, prefix: str | None = None, *,
                connect: Mapping[str, Node] | None = None,
                values: Mapping[str, Value] | None = None,
                rename: Mapping[str, str] | None = None, group: str | None = None) -> None:
        """Declare a copy of ``system`` (a subsystem) on this system,
        joined to it at the subsystem's ports (:meth:`port`).

        The names of the copy are ``prefix + "_" + name``: its elements
        (and so their branches and branch variables), its parameter
        symbols and inputs, and its nodes other than the connected ports
        and the domains' reference nodes ``gnd_*`` (which stay shared).
        ``m1_R`` is a valid name in every output (sympy, JSON,
        ``--param m1_R=2``, C and MATLAB identifiers).  Parameter values,
        source signals, friction data, declared units and tree requests
        (``keep_in_tree``, ``keep_in_links``) come along, renamed.  The
        derived model is that of the same elements declared one by one.
        The same subsystem may be included several times (different
        prefixes); ``system`` itself is not changed.  On any error the
        system is left as it was.

        Parameters
        ----------
        system : System
            The subsystem.
        prefix : str, optional
            The prefix of the copy's names (default: none, the names are
            kept; a clash is an error as for any declaration).
        connect : dict, optional
            Port of ``system`` -> node of this system it joins.  A port
            left out becomes a prefixed node (a reference-node port stays
            the reference node).
        values : dict, optional
            Values overriding the subsystem's, by the subsystem's own
            parameter or input names (``{"R": 2.0}``, not ``m1_R``).
        rename : dict, optional
            Subsystem element or symbol name -> the name to use instead
            of the prefixed one (``{"J": "J1"}``).  A parameter renamed to
            a parameter of this system is shared with it (two motors with
            one ``Kt``); any other parameter the copy brings must be new.
        group : str, optional
            The label of the inclusion in :attr:`groups`, tables and
            drawings (default: ``prefix``, else the subsystem's name).

        Raises
        ------
        ElementError
            For an unknown port, a prefix or name that clashes with a name
            of this system (an element, node, symbol or group), a system
            included into itself.
        TopologyError
            For a port joined to a node of another domain.
        ParameterError
            For an unknown or bad ``values`` entry.

        Examples
        --------
        Two identical motors from one definition, each on its own shaft:

        >>> import lineargraph as lg
        >>> motor = lg.components.dc_motor()
        >>> s = lg.System("two motors"); s.voltage_source("Vs", "a")
        >>> s.include(motor, "m1", connect={"pos": "a", "shaft": "w1"})
        >>> s.include(motor, "m2", connect={"pos": "a", "shaft": "w2"}, values={"R": 2.0})
        >>> s.state_model().states
        (i_m1_L, Omega_m1_J, i_m2_L, Omega_m2_J)
        >>> s.values["m2_R"]
        2.0
        """
        _Inclusion(self, system, prefix, connect, values, rename, group).run()

    # ------------------------------------------------------------- pipeline
    @checked_arguments
    def validate(self) -> System:
        """Check the system; raise the package's own error naming what is
        wrong.  Returns the system itself.

        >>> import lineargraph as lg
        >>> s = lg.System(); s.voltage_source("Vs", "a"); s.resistor("R", "a", "b")
        >>> s.validate()
        Traceback (most recent call last):
        ...
        lineargraph.exceptions.TopologyError: node 'b' is touched only by branch 'R'; did you mean 'a'?
        """
        if self._ends:  # (not graph.number_of_edges(), which sums every node's degree)
            # the check is pure; the system records the domains it tells (unknown ones resolved)
            branches, nodes = branch_domains(self)
            for k, d in self._edata.items():
                d["domain"] = branches[k]
            for n, dom in nodes.items():
                self._set_node_domain(n, dom)
        else:
            raise TopologyError(f"system {self.name!r} has no elements")
        check_nodes(self)  # the rest of core.validation.validate (its domain part is done)
        return self

    @checked_arguments
    def cached(self, key: Any, fn: Callable[[], T]) -> T:
        """``fn()``, computed once per ``key`` until the system changes (for
        the package: the derived trees, equations, models and friction modes
        are cached on the system this way).

        Parameters
        ----------
        key : hashable
            What is cached (e.g. ``("tree", keep_in_tree, keep_in_links)``).
        fn : callable
            Computes the value, with no argument.

        Examples
        --------
        >>> import lineargraph as lg
        >>> s = lg.System(); s.resistor("R", "a", "gnd_e", 1.0)
        >>> s.cached("answer", lambda: 42), s.cached("answer", lambda: 0)
        (42, 42)
        """
        if key not in self._cache:
            self._cache[key] = fn()
        return self._cache[key]

    @checked_arguments
    def normal_tree(self, keep_in_tree: Names | None = None,
                    keep_in_links: Names | None = None) -> NormalTree:
        """The normal tree (see :func:`lineargraph.core.tree.normal_tree`).

        Parameters
        ----------
        keep_in_tree, keep_in_links : sequence of str, optional
            Branches to keep in the tree and in the links.
        """
        kt = tuple(self.keep_in_tree if keep_in_tree is None else keep_in_tree)
        kl = tuple(self.keep_in_links if keep_in_links is None else keep_in_links)
        return self.cached(("tree", kt, kl), lambda: normal_tree(self, kt, kl))

    @checked_arguments
    def variables(self, keep_in_tree: Names | None = None,
                  keep_in_links: Names | None = None) -> Variables:
        """Primary, secondary and state variables (see :mod:`lineargraph.core.classification`).

        Parameters
        ----------
        keep_in_tree, keep_in_links : sequence of str, optional
            Tree requests (default: the system's own).
        """
        return variables(self, self.normal_tree(keep_in_tree, keep_in_links))

    @checked_arguments
    def equations(self, keep_in_tree: Names | None = None,
                  keep_in_links: Names | None = None) -> EquationSet:
        """Elemental, continuity and compatibility equations
        (see :func:`lineargraph.core.formulation.equations`).

        Parameters
        ----------
        keep_in_tree, keep_in_links : sequence of str, optional
            Tree requests (default: the system's own).
        """
        tree = self.normal_tree(keep_in_tree, keep_in_links)
        return self.cached(("eqs", tree.tree, tree.links), lambda: equations(self, tree))

    @checked_arguments
    def state_model(self, outputs: Names | None = None, keep_in_tree: Names | None = None,
                    keep_in_links: Names | None = None) -> StateModel:
        """The symbolic state model (see :func:`lineargraph.core.reduction.state_model`).

        Parameters
        ----------
        outputs : sequence of str, optional
            Output variables (names of branch variables, states or inputs).
        keep_in_tree, keep_in_links : sequence of str, optional
            Tree requests (default: the system's own).
        """
        tree = self.normal_tree(keep_in_tree, keep_in_links)
        outs = tuple(str(o) for o in outputs) if outputs is not None else ()
        key = ("model", tree.tree, tree.links, outs)
        if outputs is not None and not all(isinstance(o, str) for o in outputs):
            return state_model(self, tree, outputs=outputs)
        return self.cached(key, lambda: state_model(self, tree, outputs=outputs))

    def draw(self, view: str = "all", **kwargs: Any) -> Any:
        """Draw the linear graph, normal tree and links (see :func:`lineargraph.teaching.drawing.draw`);
        returns a matplotlib Figure.

        The drawing lives in the teaching layer, above the core: the method
        calls the view ``"draw"`` of :mod:`lineargraph.core.views`, which
        ``import lineargraph`` registers as ``"lineargraph.teaching.drawing:draw"``
        and which is imported (with matplotlib) on the first call.

        Parameters
        ----------
        view : str
            ``"all"``, ``"graph"``, ``"tree"`` ... (see :func:`lineargraph.teaching.draw`).
        **kwargs
            Options of :func:`lineargraph.teaching.draw`.
        """
        return resolve_view("draw")(self, view, **kwargs)

    # ------------------------------------------------------------------ I/O
    @checked_arguments
    def to_dict(self) -> dict[str, Any]:
        """The system as a JSON-ready dict: networkx node-link data of the
        graph, with graph attributes ``format``, ``version``, ``name``,
        ``values``, ``grounds``, ``keep_in_tree``, ``keep_in_links`` and
        (if declared) ``units``, ``ports`` (port name -> node) and ``groups``
        (:meth:`include`: label -> ``system``, ``prefix``, ``elements``,
        ``connect``, ``rename``).

        >>> import lineargraph as lg
        >>> s = lg.System("R"); s.resistor("R", "a", "gnd_e", 2.0)
        >>> d = s.to_dict(); d["graph"]["values"], d["links"][0]["param"]
        ({'R': 2.0}, 'R')
        """
        data = nx.node_link_data(self.graph, edges="links")
        data["graph"] = {
            "format": FORMAT, "version": VERSIONS[-1], "name": self.name,
            "values": dict(self._values), "grounds": sorted(self.grounds),
            "keep_in_tree": list(self.keep_in_tree), "keep_in_links": list(self.keep_in_links),
        }
        if self._meta.get("units"):
            data["graph"]["units"] = dict(self._meta["units"])
        if self._meta.get("ports"):
            data["graph"]["ports"] = dict(self._meta["ports"])
        if self._meta.get("groups"):
            data["graph"]["groups"] = _groups_copy(self._meta["groups"])
        if self.tracked:
            data["graph"]["tracked"] = dict(self.tracked)
        for e in data["links"]:
            if e.get("friction") is not None:
                e["friction"] = dict(e["friction"])
        data["links"].sort(key=lambda e: (e["order"], e["port"]))
        return data

    @classmethod
    @checked_arguments
    def from_dict(cls, data: Mapping[str, Any]) -> System:
        """Rebuild a System from :meth:`to_dict` output, through the DSL, so
        every check a model file gets applies to a saved system too.
        Nothing is executed: expressions are read with
        :func:`lineargraph.core.parsing.parse_expr`.  Files written before
        friction and pistons were element kinds (a through source with a
        ``friction`` field, a gyrator with a ``piston_area`` field) load into
        those kinds.  Bad or contradictory data is a :class:`ParseError`
        naming the element and the field.

        Parameters
        ----------
        data : dict
            The node-link data of :meth:`to_dict` (``graph``, ``nodes``,
            ``links``).

        Returns
        -------
        System

        Raises
        ------
        ParseError
            For data that is not a saved system, naming the field at fault.

        Examples
        --------
        >>> import lineargraph as lg
        >>> s = lg.System("R"); s.resistor("R", "a", "gnd_e", 2.0)
        >>> lg.System.from_dict(s.to_dict()).values
        {'R': 2.0}
        """
        return _Reader(cls, data).system

    @checked_arguments
    def to_json(self, indent: int | None = 1) -> str:
        """The system as a JSON string (see :meth:`to_dict`).

        Parameters
        ----------
        indent : int or None, optional
            Indentation of the JSON text (``None``: one line).

        Returns
        -------
        str

        Examples
        --------
        >>> import lineargraph as lg
        >>> s = lg.System(); s.resistor("R", "a", "b")
        >>> '"kind": "resistor"' in s.to_json()
        True
        """
        return json.dumps(self.to_dict(), indent=indent)

    @classmethod
    @checked_arguments
    def from_json(cls, text: str) -> System:
        """Read a system from a JSON string written by :meth:`to_json`.

        Parameters
        ----------
        text : str
            The JSON text.

        Returns
        -------
        System

        Raises
        ------
        ParseError
            When ``text`` is not valid JSON or not a saved system.

        Examples
        --------
        >>> import lineargraph as lg
        >>> s = lg.System(); s.voltage_source("Vs", "a"); s.set_values(Vs="sin(t)")
        >>> lg.System.from_json(s.to_json()).elements["Vs"].value
        sin(t)
        """
        try:
            data = json.loads(text)
        except (json.JSONDecodeError, TypeError, ValueError, RecursionError) as exc:
            # ValueError: an integer of more than 4300 digits; RecursionError: deep nesting
            raise ParseError(f"saved system: not valid JSON ({exc})") from None
        return cls.from_dict(data)

    @checked_arguments
    def save(self, path: str | os.PathLike[str]) -> None:
        """Write the system to a JSON file (see :func:`lineargraph.core.io.load`).

        Parameters
        ----------
        path : str or os.PathLike
            The file to write (overwritten), UTF-8 JSON of :meth:`to_json`.

        Examples
        --------
        >>> import lineargraph as lg, os, tempfile
        >>> s = lg.System(); s.resistor("R", "a", "b", 1.0)
        >>> path = os.path.join(tempfile.mkdtemp(), "r.json"); s.save(path)
        >>> lg.load(path).values
        {'R': 1.0}
        """
        with open(path, "w", encoding="utf-8") as fh:
            fh.write(self.to_json())


def _groups_copy(groups):
    """An independent copy of the ``groups`` graph attribute."""
    return {label: {k: (list(v) if isinstance(v, list) else dict(v) if isinstance(v, dict) else v)
                    for k, v in g.items()} for label, g in groups.items()}


def _renamed(text, name, skip=()):
    """The stored expression string ``text`` with every symbol ``x`` (but
    those in ``skip``) renamed ``name(x)``."""
    if IDENTIFIER.match(text) and text not in _NOT_SYMBOLS:
        return text if text in skip else name(text)
    expr = _parsed(text)
    return expr_text(expr.xreplace({s: sp.Symbol(name(s.name)) for s in expr.free_symbols
                                    if s.name not in skip}))


class _Inclusion:
    """One :meth:`System.include`: the subsystem's elements renamed and
    declared on a copy of the outer system, which replaces the outer
    system's state when every step succeeded (so a failed inclusion
    changes nothing)."""

    def __init__(self, outer, sub, prefix, connect, values, rename, group):
        if not isinstance(sub, System):
            raise ElementError(f"include: expected a System to include, got {type(sub).__name__}")
        if sub is outer:
            raise ElementError(f"include: system {outer.name!r} cannot include itself")
        if prefix is not None and (not isinstance(prefix, str) or not IDENTIFIER.match(prefix)
                                   or not prefix[0].isalpha()):
            # (not itself a name: a reserved word such as t makes valid names t_x)
            raise ElementError(f"include: prefix name {prefix!r} is not valid: use letters, "
                               "digits and '_', starting with a letter")
        self.where = f"include {sub.name!r}" + (f" with prefix {prefix!r}" if prefix else "")
        self.outer, self.sub, self.prefix = outer, sub, prefix
        self.connect = self._mapping(connect, "connect")
        self.values = self._mapping(values, "values")
        self.rename = self._mapping(rename, "rename")
        label = group if group is not None else prefix if prefix is not None else sub.name
        if not isinstance(label, str) or not label:
            raise ElementError(f"{self.where}: group= must be a non-empty string")
        if label in outer._meta.get("groups", {}):
            raise ElementError(f"{self.where}: group {label!r} is already an inclusion of "
                               f"{outer.name!r} (give another prefix or group=)")
        self.label = label

    def _mapping(self, m, what):
        if m is None:
            return {}
        if not isinstance(m, Mapping) or not all(isinstance(k, str) for k in m):
            raise ElementError(f"{self.where}: {what}= must be a dict with string keys")
        return dict(m)

    def name(self, x):
        """The outer name of the subsystem's element or symbol name ``x``.
        A nonlinear storage element's state of the default name (``x_k``,
        the prefix of its energy variable and the element's name) follows
        the element's new name as the DSL would name it (``x_m1_k``); any
        other name is prefixed (``m1_theta``)."""
        if x in self.rename:
            return self.rename[x]
        el = self._default_states.get(x)
        if el is not None:
            return x[:-len(el)] + self.name(el)
        return f"{self.prefix}_{x}" if self.prefix else x

    @functools.cached_property
    def _default_states(self):
        """Default-named nonlinear storage states of the subsystem -> element."""
        out = {}
        for el, (k, *rest) in self.sub._branch_keys.items():
            state = self.sub._edge(k).get("state")
            if state is not None and not rest and state.endswith("_" + el) \
                    and state not in self.rename:
                out[state] = el
        return out

    def _nodes(self):
        """Subsystem node -> outer node; checks the ports, their domains
        and the renamed internal nodes."""
        sub, outer = self.sub, self.outer
        ports = sub._meta.get("ports", {})
        mapped = {}
        for p, target in self.connect.items():
            if p not in ports:
                known = ", ".join(ports) or "none"
                raise ElementError(f"{self.where}: the subsystem has no port {p!r} (its ports: "
                                   f"{known}){suggest(p, ports)}")
            target = _node(target, f"port {p}")
            node = ports[p]
            if mapped.get(node, target) != target:
                raise TopologyError(f"{self.where}: port {p!r} is on node {node!r}, as another "
                                    f"port connected to {mapped[node]!r}, not {target!r}")
            mine, theirs = sub._node_domain(node), outer._node_domain(target)
            if mine is not None and theirs is not None and mine != theirs:
                raise TopologyError(f"{self.where}: port {p!r} ({mine}) is connected to node "
                                    f"{target!r}, which belongs to the {theirs} domain")
            mapped[node] = target
        for n in sub._nodes:
            if n in mapped:
                continue
            if domain_of_ground(n) is not None and n not in sub.grounds:
                mapped[n] = n  # a reference node gnd_*: shared
                continue
            new = f"{self.prefix}_{n}" if self.prefix else n
            if new in outer._nodes:
                raise ElementError(f"{self.where}: node {new!r} of the subsystem is already a "
                                   f"node of {outer.name!r} (connect it through a port, or "
                                   "choose another prefix)")
            mapped[n] = new
        return mapped

    def run(self):
        sub, outer = self.sub, self.outer
        for old, new in self.rename.items():
            if old not in sub._branch_keys and old not in sub.parameter_names() | sub.input_names():
                raise ElementError(f"{self.where}: rename: {old!r} is no element or symbol of the "
                                   f"subsystem{suggest(old, sub._branch_keys)}")
            _check_name(new, "rename target")
        known = sub.parameter_names() | sub.input_names()
        for k in self.values:
            if k not in known:
                raise ParameterError(f"{self.where}: values: {k!r} is no parameter or input of the "
                                     f"subsystem{suggest(k, known)}")
        for k in sorted(sub.parameter_names() - self.rename.keys()):
            new = self.name(k)
            if new in outer._params:
                owner = _holders(outer._params[new])[0]
                raise ElementError(f"{self.where}: the subsystem's parameter {k!r} would be "
                                   f"{new!r}, already a parameter of element {owner!r} (choose "
                                   f"another prefix, or share it with rename={{{k!r}: {new!r}}})")
        nodes = self._nodes()
        trial = outer.copy()
        keys = {}
        names = []
        try:
            for g in sorted(sub.grounds):
                trial.ground(nodes[g], sub._node_domain(g))
            for el, branch_keys in sub._branch_keys.items():
                new = self.name(el)
                _check_name(new)
                edges, data = [], {}
                for i, k in enumerate(branch_keys):
                    u, v = sub._ends[k]
                    d = sub._edge(k)
                    key = new if len(branch_keys) == 1 else f"{new}_{i + 1}"
                    keys[k] = key
                    dom = d.get("domain")
                    for n in (u, v):
                        trial._claim(nodes[n], DOMAINS[dom] if dom else None, new)
                    edges.append((nodes[u], nodes[v], key, dom))
                    if i == 0:
                        data = self._data(d)
                if d["kind"] in _GROUNDED and not trial._is_ground(edges[0][1], DOMAINS[dom]):
                    raise TopologyError(f"element {new!r}: a {d['kind']} connects its node to the "
                                        f"{dom} reference node; its port is connected to "
                                        f"{edges[0][1]!r}")
                trial._register(new, d["kind"], edges, data)
                if isinstance(data.get("param"), str):
                    trial._check_shared_dimension(data["param"], new)
                names.append(new)
            vals = {self.name(k): v for k, v in sub._values.items()}
            vals.update({self.name(k): v for k, v in self.values.items()})
            for k, v in vals.items():  # a parameter shared with the system: one value
                if isinstance(v, (int, float)):
                    outer._refuse_second_value(
                        k, float(v), None, instead=f"include the subsystem with "
                        f"values={{{k!r}: {outer._values.get(k, 0.0):g}}}, or share no parameter")
            trial.set_values(vals)
            units = sub._meta.get("units")
            if units:
                trial._meta.setdefault("units", {}).update(
                    {self.name(k): u for k, u in units.items()})
            for attr in ("keep_in_tree", "keep_in_links"):
                getattr(trial, attr).extend(keys.get(b, self.name(b)) for b in getattr(sub, attr))
            for x, b in sub.tracked.items():
                trial.track(self.name(x), of=keys[b])
        except LineargraphError as exc:
            raise type(exc)(f"{self.where}: {exc}") from None
        trial._meta.setdefault("groups", {})[self.label] = {
            "system": sub.name, "prefix": self.prefix, "elements": names,
            "connect": dict(self.connect), "rename": dict(self.rename)}
        vars(outer).update(vars(trial))
        outer._changed()

    def _data(self, d):
        """The renamed element data of the subsystem's edge ``d``."""
        out = {}
        name = self.name
        if d.get("state") is not None:  # nonlinear storage: its state (renamed as in its law)
            out["state"] = name(d["state"])
        for f, skip in (("param", ()), ("value", ("t",)),
                        ("law_expr", _law_variables(d.get("law"))), ("area", ())):
            if d.get(f) is not None:
                out[f] = _renamed(d[f], name, skip)
        if d.get("law") is not None:
            out["law"] = d["law"]
        if d.get("friction") is not None:
            out["friction"] = dict(d["friction"])
        if d.get("modulated"):
            out["modulated"] = True
        return out


def _symbol_field(name, where, field):
    """Refuse a saved symbol name that the DSL refuses, naming the field."""
    try:
        _check_name(name, "symbol")
    except ElementError as exc:
        raise ElementError(f"saved system, {where}: field {field!r}: {exc}") from None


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


class _Reader:
    """Reads one saved system (:meth:`System.from_dict`)."""

    def __init__(self, cls, data):
        if not isinstance(data, dict):
            raise ParseError("saved system: expected a JSON object")
        graph = _field(data, "graph", "saved system", dict)
        if graph.get("format") != FORMAT:
            raise ParseError(f"saved system: field 'graph.format' must be {FORMAT!r}")
        version = graph.get("version", VERSIONS[0])  # the first files wrote none
        if type(version) is not int or version not in VERSIONS:
            raise ParseError(f"saved system: field 'graph.version' is {version!r}; this "
                             f"lineargraph reads version {', '.join(map(str, VERSIONS))}")
        self.system = s = cls(str(_field(graph, "name", "graph", str)))
        self.friction = {}  # friction data, set once the values are (Fs >= Fc)
        self._grounds(data, graph)
        links = _field(data, "links", "saved system", list)
        by_element = {}
        for i, e in enumerate(links):
            where = f"links[{i}]"
            if not isinstance(e, dict):
                raise ParseError(f"{where}: expected an object")
            name = _field(e, "element", where, str)
            if name not in by_element:
                try:
                    _check_name(name)
                except ElementError as exc:
                    raise ElementError(f"saved system, {where}: field 'element': {exc}") from None
            for key in ("order", "port"):
                if key in e and (isinstance(e[key], bool) or not isinstance(e[key], int)):
                    raise ParseError(f"{where}: field {key!r} must be an integer")
            by_element.setdefault(name, []).append(e)
        order = sorted(by_element.items(), key=lambda kv: min(x.get("order", 0) for x in kv[1]))
        for name, edges in order:
            edges.sort(key=lambda x: x.get("port", 0))
            try:
                self._element(name, edges)
            except ParseError:
                raise
            except LineargraphError as exc:
                msg = str(exc)
                msg = msg if msg.startswith("saved system") else f"saved system, {msg}"
                raise type(exc)(msg if repr(name) in msg
                                else msg.replace("saved system, ",
                                                 f"saved system, element {name!r}: ", 1)) from None
        self._node_domains(data)
        vals = _field(graph, "values", "graph", dict, required=False) or {}
        for k, v in vals.items():
            if not isinstance(v, (int, float)) or isinstance(v, bool):
                raise ParseError(f"graph.values: value of {k!r} must be a number")
        if vals:
            s.set_values(vals)
        for name, fields in self.friction.items():
            s.set_friction(name, **fields)
        tracked = _field(graph, "tracked", "graph", dict, required=False) or {}
        for x, b in tracked.items():
            if not isinstance(b, str):
                raise ParseError(f"graph.tracked: the branch of {x!r} must be a string")
            try:
                s.track(x, of=b)
            except ElementError as exc:
                raise ElementError(f"saved system, graph.tracked: {exc}") from None
        units = _field(graph, "units", "graph", dict, required=False)
        if units:
            self._units(units)
        for key in ("keep_in_tree", "keep_in_links"):
            req = list(_field(graph, key, "graph", list, required=False) or [])
            if not all(isinstance(b, str) for b in req):
                raise ParseError(f"graph.{key}: must be a list of branch or element names")
            setattr(s, key, req)
        self._ports(_field(graph, "ports", "graph", dict, required=False) or {}, data)
        self._groups(_field(graph, "groups", "graph", dict, required=False) or {})

    def _ports(self, ports, data):
        s = self.system
        saved = {x.get("id"): x.get("domain") for x in data.get("nodes", [])
                 if isinstance(x, dict)}
        for p, node in ports.items():
            if not isinstance(node, str) or node not in s._nodes and node not in saved:
                raise ParseError(f"graph.ports: port {p!r}: node {node!r} is not a node of the "
                                 "system")
            try:
                # a port on a node no element touches yet: the node's saved domain
                s.port(p, node, domain=None if node in s._nodes else saved[node])
            except LineargraphError as exc:
                raise ParseError(f"graph.ports: {exc}") from None

    def _groups(self, groups):
        s = self.system
        seen = {}
        out = {}
        for label, g in groups.items():
            where = f"graph.groups: group {label!r}"
            if not isinstance(g, dict):
                raise ParseError(f"{where}: expected an object")
            elements = _field(g, "elements", where, list)
            for e in elements:
                if not isinstance(e, str) or e not in s._branch_keys:
                    raise ParseError(f"{where}: field 'elements': {e!r} is no element of the "
                                     "system")
                if e in seen:
                    raise ParseError(f"{where}: element {e!r} is also in group {seen[e]!r}")
                seen[e] = label
            prefix = _field(g, "prefix", where, str, required=False)
            out[label] = {"system": str(_field(g, "system", where, str)), "prefix": prefix,
                          "elements": list(elements)}
            for key in ("connect", "rename"):
                m = _field(g, key, where, dict, required=False) or {}
                if not all(isinstance(k, str) and isinstance(v, str) for k, v in m.items()):
                    raise ParseError(f"{where}: field {key!r} must map names to names")
                out[label][key] = dict(m)
        if out:
            s._meta["groups"] = out

    def _node_domains(self, data):
        """Refuse a saved node domain that is unknown or contradicts the
        domain its elements give the node."""
        node_list = data.get("nodes", [])
        if not isinstance(node_list, list):
            raise ParseError("saved system: field 'nodes' must be a list")
        for x in node_list:
            if not isinstance(x, dict) or x.get("domain") is None:
                continue
            n, dom = x.get("id"), x["domain"]
            if not isinstance(dom, str) or dom not in DOMAINS:
                raise ParseError(f"nodes: node {n!r}: field 'domain' names an unknown domain "
                                 f"{dom!r}{suggest(dom, DOMAINS) if isinstance(dom, str) else ''}")
            have = self.system._node_domain(n) if isinstance(n, str) else None
            if have is not None and have != dom:
                raise ParseError(f"nodes: node {n!r}: field 'domain' is {dom!r}, but its "
                                 f"elements make it {have}")

    def _grounds(self, data, graph):
        grounds = _field(graph, "grounds", "graph", list, required=False) or []
        node_list = data.get("nodes", [])
        if grounds and not isinstance(node_list, list):
            raise ParseError("saved system: field 'nodes' must be a list")
        nodes = {x.get("id"): x for x in node_list if isinstance(x, dict)
                 and isinstance(x.get("id"), str)} if grounds else {}
        for n in grounds:
            if not isinstance(n, str) or not isinstance(nodes.get(n, {}).get("domain"), str):
                raise ParseError(f"graph.grounds: ground {n!r} needs a string name and a node "
                                 "with a string 'domain'")
            if nodes[n]["domain"] not in DOMAINS:
                raise ParseError(f"graph.grounds: ground {n!r}: field 'domain' of its node names "
                                 f"an unknown domain {nodes[n]['domain']!r}"
                                 f"{suggest(nodes[n]['domain'], DOMAINS)}")
            self.system.ground(n, nodes[n]["domain"])

    def _units(self, units):
        s = self.system
        known = s.parameter_names() | s.input_names()
        for k, u in units.items():
            if not isinstance(u, str):
                raise ParseError(f"graph.units: unit of {k!r} must be a string")
            if k not in known:
                raise ParseError(f"graph.units: {k!r} is no parameter or input of the system")
            try:
                dimension(u)
            except UnitError as exc:
                raise ParseError(f"graph.units: parameter {k!r}: {exc}") from None
        s._meta["units"] = dict(units)

    @staticmethod
    def _declare(where, field, declare):
        """Run the DSL call ``declare``; its error names the field at fault
        (the nodes for a topology error, the element field for a name clash
        on the element's own names, else ``field``)."""
        try:
            declare()
        except LineargraphError as exc:
            msg = str(exc)
            if "field" in msg:
                raise
            if isinstance(exc, TopologyError):
                hint = "fields 'source', 'target'" + (" and 'domain'" if "domain" in msg else "")
                hint = hint if "domain" in msg else "fields 'source' and 'target'"
            elif ": its name " in msg or ": its input " in msg or " variable " in msg.split(
                    " is the ")[0]:
                hint = "field 'element'"
            else:
                hint = f"field {field!r}"
            raise type(exc)(f"saved system, {where} ({hint}): "
                            + msg.split(f"{where}: ", 1)[-1]) from None

    def _structure(self, name, kind, edges):
        """Refuse links that contradict the element's kind: the number of
        branches, their ports and keys."""
        where = f"element {name!r}"
        k = KINDS[kind]
        two_port = k.etype in (EnergyType.TRANSFORMER, EnergyType.GYRATOR)
        if len(edges) != (2 if two_port else 1):
            raise ParseError(
                f"{where}: {len(edges)} links for a {kind}, which has "
                + ("two ports" if two_port else "one branch")
                + " (a duplicate branch or a duplicate element name)")
        ports = (1, 2) if two_port else (0,)
        keys = (f"{name}_1", f"{name}_2") if two_port else (name,)
        for i, x in enumerate(edges):
            if "port" in x and x["port"] not in ports:
                raise ParseError(f"{where}: field 'port' is {x['port']!r}, but a {kind} has "
                                 f"port{'s' if two_port else ''} "
                                 f"{' and '.join(map(str, ports))}")
            if "key" in x and x["key"] != keys[i]:
                raise ParseError(f"{where}: field 'key' is {x['key']!r}, but the branch of a "
                                 f"{kind} {name!r} is {keys[i]!r}")
        if two_port and len({x.get("port", i + 1) for i, x in enumerate(edges)}) != 2:
            raise ParseError(f"{where}: field 'port' is the same on both links")

    def _kind_fields(self, name, kind, edges):
        """Refuse element data fields the kind has not (or on a second
        port) and a domain the kind cannot be in."""
        where = f"element {name!r}"
        k = KINDS[kind]
        two_port = len(edges) == 2
        allowed = _KIND_FIELDS.get(kind, _KIND_FIELDS.get(k.etype))
        for i, x in enumerate(edges):
            for f in _DATA_FIELDS + ("piston_area",):
                if x.get(f) is None or (i == 0 and f in allowed) or (
                        # the second port may repeat the parameter (checked equal) and the area
                        i == 1 and (f == "param" or f in allowed & {"area", "piston_area"}
                                    and x[f] == edges[0].get(f))):
                    continue
                raise ParseError(f"{where}: field {f!r} does not belong to "
                                 + ("the second port of " if i else "")
                                 + f"an element of kind {kind!r}")
        domains = (k.domains if k.domains is not None and two_port
                   else [k.domain] * len(edges) if k.domain is not None else None)
        for i, x in enumerate(edges):
            dom = x.get("domain")
            if dom is None:
                continue
            if not isinstance(dom, str) or dom not in DOMAINS:
                raise ParseError(f"{where}: field 'domain' names an unknown domain {dom!r}"
                                 f"{suggest(dom, DOMAINS) if isinstance(dom, str) else ''}")
            allowed_doms = ([domains[i]] if domains is not None
                            else k.domains if k.domains is not None and not two_port else None)
            if allowed_doms is not None and dom not in allowed_doms:
                raise ParseError(f"{where}: field 'domain' is {dom!r}, but "
                                 + (f"port {i + 1} of " if two_port else "")
                                 + f"an element of kind {kind!r} is "
                                 + " or ".join(allowed_doms))

    def _element(self, name, edges):
        s = self.system
        where = f"element {name!r}"
        e = edges[0]
        kind = _field(e, "kind", where, str)
        if kind not in KINDS:
            raise ElementError(f"saved system, {where}: field 'kind' names an unknown element "
                               f"kind {kind!r}{suggest(kind, KINDS)}")
        self._structure(name, kind, edges)
        for x in edges:
            for key, want in (("kind", kind), ("etype", KINDS[kind].etype.value)):
                if key in x and x[key] != want:
                    raise ParseError(f"{where}: field {key!r} is {x[key]!r} on one branch, "
                                     f"but the element is a {kind} ({want!r})")
        friction = e.get("friction")
        if friction is not None and kind not in ("friction", "through_source"):
            raise ParseError(f"{where}: field 'friction' belongs to a friction element, "
                             f"not a {kind}")
        if kind == "friction" and friction is None:
            raise ParseError(f"{where}: missing field 'friction'")
        area = e.get("area", e.get("piston_area"))
        if "area" in e and "piston_area" in e and e["area"] != e["piston_area"]:
            raise ParseError(f"{where}: fields 'area' and 'piston_area' differ")
        if area is not None and kind not in ("piston", "gyrator"):
            raise ParseError(f"{where}: field 'area' belongs to a piston, not a {kind}")
        self._kind_fields(name, kind, edges)
        src, dst = _field(e, "source", where), _field(e, "target", where)
        dom = _field(e, "domain", where, str, required=False)
        param = _field(e, "param", where, str, required=False)
        if kind in ("transformer", "gyrator", "piston"):
            if len(edges) != 2:
                raise ParseError(f"{where}: a {kind} needs two port branches, found {len(edges)}")
            e2 = edges[1]
            p = parse_expr(param, f"{where} field 'param'") if param is not None else None
            p2 = e2.get("param")
            if p2 is not None and (not isinstance(p2, str)
                                   or parse_expr(p2, f"{where} field 'param'") != p):
                raise ParseError(f"{where}: field 'param' differs between the two ports "
                                 f"({param!r} and {p2!r})")
            ports = ((src, dst), (_field(e2, "source", where), _field(e2, "target", where)))
            doms = (dom, _field(e2, "domain", where, str, required=False))
            if kind == "piston" or area is not None:
                if not isinstance(area, str) or not IDENTIFIER.match(area):
                    fld = "area" if "area" in e else "piston_area"
                    raise ParseError(f"{where}: field {fld!r} must be a symbol name, got {area!r}")
                if p is not None and p != 1 / sp.Symbol(area):
                    raise ParseError(f"{where}: field 'param' is {param!r}, but a piston of "
                                     f"area {area} has the modulus 1/{area}")
                _symbol_field(area, where, "area" if "area" in e else "piston_area")
                self._declare(where, "area", lambda: s.piston(name, ports[0], ports[1], area))
            else:
                modulated = e.get("modulated", False)
                if not isinstance(modulated, bool):
                    raise ParseError(f"{where}: field 'modulated' must be true or false")
                self._declare(where, "param", lambda: getattr(s, kind)(
                    name, ports[0], ports[1], p, domains=doms, modulated=modulated))
        elif kind in ("across_source", "through_source", "friction"):
            val = _field(e, "value", where, str, required=False)
            val = parse_expr(val, f"{where} field 'value'") if val is not None else None
            if friction is not None:
                if not isinstance(friction, dict) or set(friction) - set(Friction.FIELDS):
                    raise ParseError(f"{where}: field 'friction' must be an object with keys "
                                     + ", ".join(Friction.FIELDS))
                self.friction[name] = {k: v for k, v in friction.items() if v is not None}
                kind = "through_source"
            self._declare(where, "value", lambda: getattr(s, kind)(name, src, dst, val,
                                                                    domain=dom))
        elif kind in ("nonlinear_A", "nonlinear_T"):
            if _field(e, "law", where, str) != "storage":
                raise ParseError(f"{where}: field 'law' of nonlinear storage must be 'storage'")
            state = _field(e, "state", where, str)
            _symbol_field(state, where, "state")
            law = parse_expr(_field(e, "law_expr", where, str), f"{where} field 'law_expr'")
            self._declare(where, "law_expr", lambda: s.nonlinear_storage(
                name, src, dst, type=kind[-1], law=law, domain=dom, state=state))
        elif kind == "nonlinear":
            which = _field(e, "law", where, str)
            if which not in ("through", "across"):
                raise ParseError(f"{where}: field 'law' must be 'through' or 'across'")
            law = parse_expr(_field(e, "law_expr", where, str), f"{where} field 'law_expr'")
            self._declare(where, "law_expr",
                          lambda: s.nonlinear(name, src, dst, domain=dom, **{which: law}))
        else:
            if param is not None and not param.isidentifier():
                raise ParseError(f"{where}: field 'param' must be a symbol name, got {param!r}")
            if param is not None:
                _symbol_field(param, where, "param")
            self._declare(where, "param", lambda: s.add(kind, name, src, dst, symbol=param))
