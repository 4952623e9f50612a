"""Element kinds: energy types, elemental laws and parameter units.

One enum, :class:`EnergyType`, classifies every branch.  One table,
:data:`KINDS`, maps each kind name (``"capacitor"``, ``"mass"``,
``"spring"`` ...) to its domain, energy type, the form of its law and the
SI unit of its parameter.  A mechanical element is the same physics class
as its electrical analogue with other vocabulary.

Sign convention (one for every branch): a branch from node ``n1`` to node
``n2`` has across variable ``a = x(n1) - x(n2)`` and through variable
``f`` flowing from ``n1`` to ``n2`` inside the element, so ``a*f`` is the
power the element takes in.

Laws (each written once, in :mod:`lineargraph.core.laws`; :attr:`ElementKind.law`),
with ``p`` the element's parameter:

=========  =============================  ===============================
form       law                            kinds
=========  =============================  ===============================
A          ``f = p * da/dt``              capacitor, mass, inertia,
                                          fluid_capacitance,
                                          thermal_capacitance
T          ``a = p * df/dt``              inductor, fluid_inertance
T, stiff   ``df/dt = p * a``              spring, torsional_spring
D          ``a = p * f``                  resistor, fluid_resistance,
                                          thermal_resistance
D, cond.   ``f = p * a``                  damper, rot_damper
=========  =============================  ===============================

Two-ports (port 1 and port 2, each a branch; net power in is zero,
``a1*f1 + a2*f2 = 0``):

* transformer, ratio ``N``: ``a1 = N*a2`` and ``f2 = -N*f1``.  A DC motor
  with its electrical port first (``V = Kt*Omega``, ``T = -Kt*i``), a gear
  (``Omega1 = n*Omega2``), a rack and pinion with its translational port
  first (``U = rho*Omega``).
* gyrator, modulus ``G``: ``a1 = G*f2`` and ``a2 = -G*f1``.  A piston of
  area ``A`` with its mechanical port first has ``G = 1/A``
  (``U = Q/A``, ``F = -A*P``): the kind ``piston``, whose element keeps
  its area symbol ``A`` (see :meth:`lineargraph.System.piston`).

Friction (kind ``friction``) is a through source in the translational or
rotational domain whose element carries its :class:`Friction` data (the
Coulomb level is the source's own value); :mod:`lineargraph.sim.friction`
simulates it as a hybrid stick/slip element.

Examples
--------
>>> from lineargraph.core.elements import KINDS, EnergyType
>>> KINDS["spring"].etype is EnergyType.T, KINDS["spring"].param_unit
(True, 'N/m')
>>> KINDS["spring"].law, KINDS["nonlinear"].law, KINDS["across_source"].law
(<law stiffness>, <law nonlinear>, None)
>>> KINDS["piston"].etype is EnergyType.GYRATOR, KINDS["friction"].domains
(True, ('translational', 'rotational'))
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import Enum
import math
import numbers
from typing import TYPE_CHECKING

from .domains import DOMAINS
from . import laws
from ..exceptions import ParameterError

if TYPE_CHECKING:
    import sympy as sp

__all__ = ["EnergyType", "ElementKind", "KINDS", "Element", "Friction", "PRIORITY",
           "ENERGY_VARIABLES"]


class EnergyType(Enum):
    """Energy type of a branch."""

    A = "A"  #: across storage (C, m, J, Cf, Ct)
    T = "T"  #: through storage (L, k, torsional k, If)
    D = "D"  #: dissipation (R, B, rotational B, Rf, Rt, nonlinear)
    ACROSS_SOURCE = "SA"  #: ideal across source
    THROUGH_SOURCE = "ST"  #: ideal through source
    TRANSFORMER = "TF"  #: one port of an ideal transformer
    GYRATOR = "GY"  #: one port of an ideal gyrator

    @property
    def is_source(self) -> bool:
        return self in (EnergyType.ACROSS_SOURCE, EnergyType.THROUGH_SOURCE)

    @property
    def is_storage(self) -> bool:
        return self in (EnergyType.A, EnergyType.T)

    @property
    def is_two_port(self) -> bool:
        return self in (EnergyType.TRANSFORMER, EnergyType.GYRATOR)


#: Normal-tree priority of each energy type (lower goes in first).
PRIORITY = {
    EnergyType.ACROSS_SOURCE: 0,
    EnergyType.A: 1,
    EnergyType.D: 2,
    EnergyType.TRANSFORMER: 2,
    EnergyType.GYRATOR: 2,
    EnergyType.T: 3,
    EnergyType.THROUGH_SOURCE: 4,
}


@dataclass(frozen=True)
class ElementKind:
    """A kind of element.

    Parameters
    ----------
    name : str
        Kind name used in the DSL and in saved systems.
    domain : str or None
        Domain name, or None for kinds valid in every domain (sources,
        nonlinear dissipators, two-ports).
    etype : EnergyType
    inverse : bool
        True when the parameter is a conductance or stiffness
        (``f = p*a``, ``df/dt = p*a``) rather than a resistance,
        capacitance or inductance.
    param_unit : str or None
        SI unit of the parameter, in pint syntax.
    description : str
    law : lineargraph.core.laws.Law or None
        The kind's elemental law (None for a source); the only place its
        equations are written (see :mod:`lineargraph.core.laws`).
    domains : tuple of str or None
        For a kind valid in some domains only: for a two-port, the domain
        of each port (a piston: translational, fluid); for a one-port, the
        domains it may be in (friction: translational or rotational).
    """

    name: str
    domain: str | None
    etype: EnergyType
    inverse: bool = False
    param_unit: str | None = None
    description: str = ""
    law: object = None
    domains: tuple | None = None


#: The law of a kind by its energy type and ``inverse`` flag (sources have none).
LAW_OF = {
    (EnergyType.A, False): laws.CAPACITIVE,
    (EnergyType.T, False): laws.INDUCTIVE,
    (EnergyType.T, True): laws.STIFFNESS,
    (EnergyType.D, False): laws.RESISTIVE,
    (EnergyType.D, True): laws.CONDUCTIVE,
    (EnergyType.TRANSFORMER, False): laws.TRANSFORMER,
    (EnergyType.GYRATOR, False): laws.GYRATOR,
}


def _k(name, domain, etype, inverse, unit, desc, law=None, domains=None):
    law = law if law is not None else LAW_OF.get((etype, inverse))
    return ElementKind(name, domain, etype, inverse, unit, desc, law, domains)


A, T, D = EnergyType.A, EnergyType.T, EnergyType.D
KINDS = {
    k.name: k
    for k in (
        _k("capacitor", "electrical", A, False, "F", "capacitance C: i = C dV/dt"),
        _k("mass", "translational", A, False, "kg", "mass m: F = m dU/dt (to the inertial reference)"),
        _k("inertia", "rotational", A, False, "kg*m^2", "moment of inertia J: T = J dOmega/dt"),
        _k("fluid_capacitance", "fluid", A, False, "m^3/Pa", "fluid capacitance Cf: Q = Cf dP/dt"),
        _k("thermal_capacitance", "thermal", A, False, "J/K", "thermal capacitance Ct: q = Ct dTheta/dt"),
        _k("inductor", "electrical", T, False, "H", "inductance L: V = L di/dt"),
        _k("spring", "translational", T, True, "N/m", "stiffness k: dF/dt = k U"),
        _k("torsional_spring", "rotational", T, True, "N*m/rad", "torsional stiffness K: dT/dt = K Omega"),
        _k("fluid_inertance", "fluid", T, False, "Pa*s^2/m^3", "fluid inertance If: P = If dQ/dt"),
        _k("resistor", "electrical", D, False, "ohm", "resistance R: V = R i"),
        _k("damper", "translational", D, True, "N*s/m", "viscous damping B: F = B U"),
        _k("rot_damper", "rotational", D, True, "N*m*s/rad", "rotational damping B: T = B Omega"),
        _k("fluid_resistance", "fluid", D, False, "Pa*s/m^3", "fluid resistance Rf: P = Rf Q"),
        _k("thermal_resistance", "thermal", D, False, "K/W", "thermal resistance Rt: Theta = Rt q"),
        _k("nonlinear", None, D, False, None, "nonlinear dissipator: f = g(a) or a = h(f)",
           laws.NONLINEAR),
        _k("nonlinear_A", None, A, False, None,
           "nonlinear A-type storage: de/dt = f, a = phi(e) (e: charge, momentum, volume, heat)",
           laws.NONLINEAR_A),
        _k("nonlinear_T", None, T, False, None,
           "nonlinear T-type storage: de/dt = a, f = phi(e) (e: flux linkage, displacement, "
           "angle, pressure momentum)", laws.NONLINEAR_T),
        _k("across_source", None, EnergyType.ACROSS_SOURCE, False, None, "ideal across source: a = u(t)"),
        _k("through_source", None, EnergyType.THROUGH_SOURCE, False, None, "ideal through source: f = u(t)"),
        _k("transformer", None, EnergyType.TRANSFORMER, False, None, "a1 = N a2, f2 = -N f1"),
        _k("gyrator", None, EnergyType.GYRATOR, False, None, "a1 = G f2, a2 = -G f1"),
        _k("piston", None, EnergyType.GYRATOR, False, None,
           "piston of area A: a gyrator of modulus 1/A, U = Q/A, F = -A P",
           domains=("translational", "fluid")),
        _k("friction", None, EnergyType.THROUGH_SOURCE, False, None,
           "Coulomb/static/viscous/Stribeck friction: a through source f = Fc "
           "(stick/slip when simulated)", domains=("translational", "rotational")),
    )
}
assert all(k.domain is None or k.domain in DOMAINS for k in KINDS.values())
assert all(d in DOMAINS for k in KINDS.values() for d in k.domains or ())


#: The energy variable of a storage element by domain and energy type
#: (``"A"``: the integral of the through variable, ``"T"``: of the across
#: variable): ``(prefix of its state symbol, name, SI unit)``; a nonlinear
#: storage element's state is ``prefix_name`` (:meth:`lineargraph.System.nonlinear_storage`),
#: and its law is written in ``prefix`` or that name.
ENERGY_VARIABLES = {
    ("electrical", "A"): ("q", "charge", "C"),
    ("electrical", "T"): ("lambda", "flux linkage", "Wb"),
    ("translational", "A"): ("p", "momentum", "kg*m/s"),
    ("translational", "T"): ("x", "displacement", "m"),
    ("rotational", "A"): ("h", "angular momentum", "kg*m^2/s"),
    ("rotational", "T"): ("theta", "angle", "rad"),
    ("fluid", "A"): ("V", "volume", "m^3"),
    ("fluid", "T"): ("Gamma", "pressure momentum", "Pa*s"),
    ("thermal", "A"): ("H", "heat", "J"),
}
assert {d for d, _ in ENERGY_VARIABLES} == set(DOMAINS)


def friction_number(element, what, v, positive=False):
    """``v`` as a float, checked as a friction level ``what`` of ``element``
    (for the package: shared by :class:`Friction` and
    :class:`~lineargraph.core.system.System`).

    Parameters
    ----------
    element : str
        The friction element's name (for the message).
    what : str
        The level's name (``"Fc"``, ``"Fs"``, ``"Bv"``, ...).
    v : real
        The value.
    positive : bool
        Refuse 0 as well as a negative value.

    Raises
    ------
    ParameterError
        ``v`` is not a finite real number, or is negative (or zero).

    Examples
    --------
    >>> friction_number("f", "Fc", 2)
    2.0
    >>> friction_number("f", "vs", 0, positive=True)
    Traceback (most recent call last):
    ...
    lineargraph.exceptions.ParameterError: friction 'f': vs must be positive, got 0.0
    """
    if isinstance(v, bool) or not isinstance(v, numbers.Real) or not math.isfinite(float(v)):
        raise ParameterError(f"friction {element!r}: {what} must be a finite number, got {v!r}")
    v = float(v)
    if v < 0 or (positive and v == 0):
        raise ParameterError(f"friction {element!r}: {what} must be "
                             f"{'positive' if positive else 'non-negative'}, got {v}")
    return v


@dataclass(frozen=True)
class Friction:
    """Friction data of a friction element (values in SI units); its
    Coulomb level ``Fc`` is the element's own source value.

    Attributes
    ----------
    static : float or None
        Static (breakaway) limit ``Fs >= Fc``; None: equal to ``Fc``.
    viscous : float
        Viscous coefficient ``Bv`` (0 for none).
    stribeck_velocity : float or None
        Stribeck velocity ``vs``; None for no Stribeck term.
    smooth : float or None
        Velocity scale of the tanh approximation; None for the exact
        stick/slip simulation.

    Examples
    --------
    >>> Friction.from_fields("Ffr", Fs=2.5, Bv=0.1).as_fields()
    {'Fs': 2.5, 'Bv': 0.1, 'vs': None, 'smooth': None}
    >>> Friction.from_fields("Ffr", Bv=-1)
    Traceback (most recent call last):
    ...
    lineargraph.exceptions.ParameterError: friction 'Ffr': Bv must be non-negative, got -1.0
    """

    static: float | None = None
    viscous: float = 0.0
    stribeck_velocity: float | None = None
    smooth: float | None = None

    #: Field names in saved systems and in :func:`lineargraph.sim.friction.mark`.
    FIELDS = ("Fs", "Bv", "vs", "smooth")

    @classmethod
    def from_fields(cls, element: str, Fs: float | None = None, Bv: float = 0.0,
                    vs: float | None = None, smooth: float | None = None) -> Friction:
        """Checked friction data of ``element`` from the keyword fields
        ``Fs``, ``Bv``, ``vs``, ``smooth``; raises :class:`ParameterError`
        naming the element and the field."""
        return cls(None if Fs is None else friction_number(element, "Fs", Fs),
                   friction_number(element, "Bv", Bv),
                   None if vs is None else friction_number(element, "vs", vs, positive=True),
                   None if smooth is None else friction_number(element, "smooth", smooth,
                                                                positive=True))

    #: Suffixes of the symbols a friction element's laws use besides its
    #: input (:func:`lineargraph.sim.friction.friction_law`).
    SUFFIXES = ("static", "vs", "eps", "viscous", "dir")

    @classmethod
    def symbol_names(cls, element: str) -> tuple[str, ...]:
        """The names of the symbols of friction element ``element`` besides
        its input (Coulomb level): static limit, Stribeck velocity,
        smoothing scale, viscous coefficient and direction.

        Parameters
        ----------
        element : str
            The friction element's name.

        Returns
        -------
        tuple of str

        Examples
        --------
        >>> Friction.symbol_names("Ffr")
        ('Ffr_static', 'Ffr_vs', 'Ffr_eps', 'Ffr_viscous', 'Ffr_dir')
        """
        return tuple(f"{element}_{x}" for x in cls.SUFFIXES)

    def as_fields(self) -> dict[str, float | None]:
        """The data as the dict of fields :meth:`from_fields` takes."""
        return {"Fs": self.static, "Bv": self.viscous, "vs": self.stribeck_velocity,
                "smooth": self.smooth}

    def static_limit(self, element: str, coulomb: float) -> float:
        """The static limit given the Coulomb level ``coulomb``, checked
        ``Fs >= Fc`` (:class:`ParameterError` naming the element)."""
        fs = coulomb if self.static is None else self.static
        if fs < coulomb:
            raise ParameterError(f"friction {element!r}: static limit Fs={fs} is below the "
                                 f"Coulomb level Fc={coulomb}")
        return fs


@dataclass(frozen=True)
class Element:
    """One declared element: a one-port (one branch) or a two-port (two).

    Attributes
    ----------
    name : str
    kind : ElementKind
    branches : tuple of str
        Branch keys in the graph: ``(name,)`` or ``(name_1, name_2)``.
    param : sympy.Expr or None
        Parameter (a symbol named after the element by default; for a
        two-port the ratio or modulus, possibly an expression).
    value : sympy.Expr or None
        For a source: its value (constant, symbol or expression of ``t``);
        the source's input symbol is its name.
    law : tuple or None
        For a nonlinear dissipator: ``("through", expr)`` meaning
        ``f = expr(a)`` or ``("across", expr)`` meaning ``a = expr(f)``,
        with the element's own variable written as the symbol ``a`` or
        ``f`` respectively (see :meth:`lineargraph.System.nonlinear`).
    area : sympy.Symbol or None
        For a piston: its area symbol (``param`` is the modulus ``1/area``).
    friction : Friction or None
        For a friction element: its friction data.
    state : str or None
        For a nonlinear storage element: the name of its state, the
        energy variable its law ``("storage", phi)`` is written in.
    modulated : bool
        For a two-port: True when its modulus may be an expression of
        states and inputs (a modulated transformer or gyrator, MTF/MGY).
    """

    name: str
    kind: ElementKind
    branches: tuple[str, ...]
    param: sp.Expr | None = None
    value: sp.Expr | None = None
    law: tuple[str, sp.Expr] | None = None
    area: sp.Symbol | None = None
    friction: Friction | None = None
    state: str | None = None
    modulated: bool = False

    @property
    def etype(self) -> EnergyType:
        return self.kind.etype
