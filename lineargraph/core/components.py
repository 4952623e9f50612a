"""A component library: the parts of the thesis and of the textbooks as
subsystems with ports, to :meth:`lineargraph.System.include` in a model.

Each function returns a new :class:`~lineargraph.System` whose external
nodes are declared ports (:meth:`~lineargraph.System.port`); include it
with a prefix and connect its ports to nodes of the model::

    s.include(lg.components.dc_motor(R=0.5), "m1", connect={"pos": "a", "shaft": "w1"})

Parameters are symbols named as in the tables below (prefixed when
included: ``m1_R``); a value given to the function (SI units, or a string
with a unit) is stored with the component and comes along, and the
``values=`` of :meth:`~lineargraph.System.include` overrides it.  A
reference port (``gnd_e``, ``gnd_t``, ``gnd_r``, ``gnd_f``, ``gnd_th``)
left unconnected stays the model's reference node.  The units are those
of the element kinds (:func:`lineargraph.core.quantities.parameter_unit`,
shown by ``lineargraph check`` and the element table).

Examples
--------
>>> import lineargraph as lg
>>> s = lg.System("motor on a load"); s.voltage_source("Vs", "a")
>>> s.include(lg.components.dc_motor(), "m", connect={"pos": "a", "shaft": "w"})
>>> s.state_model().states
(i_m_L, Omega_m_J)
"""

from .._api import Value, checked_arguments
from ..exceptions import ParameterError
from .system import System

__all__ = ["dc_motor", "gearbox", "rack_and_pinion", "pressurised_tank", "hydraulic_line",
           "piston_chamber", "voice_coil", "thermal_wall"]


def _flag(function, name, value):
    if not isinstance(value, bool):
        raise ParameterError(f"{function}: {name} must be True or False, got {value!r}")
    return value


def _valued(s, **values):
    """``s`` with the values given (None: the parameter stays symbolic)."""
    s.set_values({k: v for k, v in values.items() if v is not None})
    return s


@checked_arguments
def dc_motor(R: Value | None = None, L: Value | None = None, Kt: Value | None = None,
             J: Value | None = None, B: Value | None = None, *,
             damper_first: bool = False) -> System:
    """A permanent-magnet DC motor: armature resistance and inductance, the
    electromechanical transformer, the rotor's inertia and viscous friction
    (thesis chapter 3).

    ==========  =========================  ====================  =============
    element     kind                       nodes                 parameter
    ==========  =========================  ====================  =============
    ``R``       resistor                   ``a -> b``            ``R`` (ohm)
    ``L``       inductor                   ``b -> c``            ``L`` (H)
    ``motor``   transformer                ``(c, gnd_e)``,       ``Kt``
                                           ``(w, gnd_r)``        (V s/rad)
    ``J``       inertia (rotor)            ``w``                 ``J`` (kg m^2)
    ``B``       rotational damper (rotor)  ``w``                 ``B``
                                                                 (N m s/rad)
    ==========  =========================  ====================  =============

    Equations: ``V = R i + L di/dt + Kt Omega``, ``J dOmega/dt = Kt i - B
    Omega - T_load``; from the terminal voltage to the speed,
    ``Omega/V = Kt / ((L s + R)(J s + B) + Kt**2)``.

    Ports: ``pos`` (node ``a``) and ``neg`` (``gnd_e``), the electrical
    terminals; ``shaft`` (``w``); ``gnd_r``, the rotational reference (the
    housing).

    Parameters
    ----------
    R, L, Kt, J, B : float or str, optional
        Values (SI, or strings with units); None keeps a parameter symbolic.
    damper_first : bool
        Declare ``B`` before ``J`` (the order of declaration orders the
        branches in the listings of the normal tree; thesis chapter 4).

    Returns
    -------
    System

    Examples
    --------
    >>> import lineargraph as lg
    >>> s = lg.System(); s.voltage_source("V", "a")
    >>> s.include(dc_motor(), connect={"pos": "a"})
    >>> s.state_model().rhs
    (-Kt*Omega_J/L - R*i_L/L + V/L, -B*Omega_J/J + Kt*i_L/J)
    """
    _flag("dc_motor", "damper_first", damper_first)
    s = System("DC motor")
    s.resistor("R", "a", "b")
    s.inductor("L", "b", "c")
    s.transformer("motor", ("c", "gnd_e"), ("w", "gnd_r"), "Kt")  # V = Kt*Omega, T = Kt*i
    rotor = [lambda: s.inertia("J", "w"), lambda: s.rot_damper("B", "w")]
    for declare in reversed(rotor) if damper_first else rotor:
        declare()
    for port, node in (("pos", "a"), ("neg", "gnd_e"), ("shaft", "w"), ("gnd_r", "gnd_r")):
        s.port(port, node)
    return _valued(s, R=R, L=L, Kt=Kt, J=J, B=B)


@checked_arguments
def gearbox(n: Value | None = None, J1: Value | None = None, J2: Value | None = None,
            B1: Value | None = None, B2: Value | None = None, *,
            damping: bool = True) -> System:
    """An ideal gear of ratio ``n`` (input speed = ``n`` x output speed)
    with the inertias of its input and output shafts and their bearings'
    viscous friction.

    =========  =========================  =======================  ================
    element    kind                       nodes                    parameter
    =========  =========================  =======================  ================
    ``J1``     inertia (input shaft)      ``w1``                   ``J1`` (kg m^2)
    ``B1``     rotational damper          ``w1``                   ``B1`` (N m s/rad)
    ``gear``   transformer                ``(w1, gnd_r)``,         ``n``
                                          ``(w2, gnd_r)``
    ``J2``     inertia (output shaft)     ``w2``                   ``J2`` (kg m^2)
    ``B2``     rotational damper          ``w2``                   ``B2`` (N m s/rad)
    =========  =========================  =======================  ================

    Equations: ``Omega_1 = n Omega_2``, ``T_2 = n T_1``; the two inertias
    store energy in one state, the output speed, with the reflected
    inertia ``J2 + n**2 J1`` and friction ``B2 + n**2 B1``.

    Ports: ``input`` (``w1``), ``output`` (``w2``), ``gnd_r``.

    Parameters
    ----------
    n, J1, J2, B1, B2 : float or str, optional
        Values; None keeps a parameter symbolic.
    damping : bool
        Declare the bearings' dampers ``B1`` and ``B2`` (False: none).

    Returns
    -------
    System

    Examples
    --------
    >>> import lineargraph as lg
    >>> s = lg.System(); s.torque_source("T", "w")
    >>> s.include(gearbox(damping=False), connect={"input": "w"})
    >>> s.state_model().rhs
    (T*n/(J1*n**2 + J2),)
    """
    _flag("gearbox", "damping", damping)
    s = System("gearbox")
    s.inertia("J1", "w1")
    if damping:
        s.rot_damper("B1", "w1")
    s.transformer("gear", ("w1", "gnd_r"), ("w2", "gnd_r"), "n")  # Omega_1 = n*Omega_2
    s.inertia("J2", "w2")
    if damping:
        s.rot_damper("B2", "w2")
    for port, node in (("input", "w1"), ("output", "w2"), ("gnd_r", "gnd_r")):
        s.port(port, node)
    return _valued(s, n=n, J1=J1, J2=J2, B1=B1 if damping else None, B2=B2 if damping else None)


@checked_arguments
def rack_and_pinion(rho: Value | None = None, J: Value | None = None,
                    B: Value | None = None) -> System:
    """A pinion of radius ``rho`` (with its inertia and bearing friction)
    driving a rack: rack velocity = ``rho`` x pinion speed.

    =========  =====================  =======================  ================
    element    kind                   nodes                    parameter
    =========  =====================  =======================  ================
    ``J``      inertia (pinion)       ``w``                    ``J`` (kg m^2)
    ``B``      rotational damper      ``w``                    ``B`` (N m s/rad)
    ``rack``   transformer            ``(v, gnd_t)``,          ``rho`` (m/rad)
                                      ``(w, gnd_r)``
    =========  =====================  =======================  ================

    Equations: ``U = rho Omega``, ``T = rho F``; the pinion's inertia
    seen at the rack is the mass ``J/rho**2``.

    Ports: ``shaft`` (``w``), ``rack`` (``v``), ``gnd_r``, ``gnd_t``.

    Parameters
    ----------
    rho, J, B : float or str, optional
        Values; None keeps a parameter symbolic.

    Returns
    -------
    System

    Examples
    --------
    >>> import lineargraph as lg
    >>> s = lg.System(); s.torque_source("T", "w"); s.mass("m", "x")
    >>> s.include(rack_and_pinion(), connect={"shaft": "w", "rack": "x"})
    >>> s.state_model().rhs
    (-B*Omega_J/(J + m*rho**2) + T/(J + m*rho**2),)
    """
    s = System("rack and pinion")
    s.inertia("J", "w")
    s.rot_damper("B", "w")
    s.transformer("rack", ("v", "gnd_t"), ("w", "gnd_r"), "rho")  # U = rho*Omega
    for port, node in (("shaft", "w"), ("rack", "v"), ("gnd_r", "gnd_r"), ("gnd_t", "gnd_t")):
        s.port(port, node)
    return _valued(s, rho=rho, J=J, B=B)


@checked_arguments
def pressurised_tank(C: Value | None = None, Ro: Value | None = None) -> System:
    """A tank (fluid capacitance ``C``: the volume stored per pressure,
    ``A/(rho g)`` for an open tank, ``V/(kappa p)`` for a gas-pressurised
    one) emptying through an orifice (linearised fluid resistance ``Ro``).

    =======  ===================  ================  ==================
    element  kind                 nodes             parameter
    =======  ===================  ================  ==================
    ``C``    fluid capacitance    ``p``             ``C`` (m^3/Pa)
    ``Ro``   fluid resistance     ``p -> out``      ``Ro`` (Pa s/m^3)
    =======  ===================  ================  ==================

    Equations: ``C dP/dt = Q_in - Q_out``, ``Q_out = (P - P_out)/Ro``;
    with the outlet open (``P_out = 0``) the tank drains with the time
    constant ``Ro C``.

    Ports: ``tank`` (``p``, to fill it), ``out`` (the orifice's outlet),
    ``gnd_f``.

    Parameters
    ----------
    C, Ro : float or str, optional
        Values; None keeps a parameter symbolic.

    Returns
    -------
    System

    Examples
    --------
    >>> import lineargraph as lg
    >>> s = lg.System(); s.flow_source("Qin", "p1")
    >>> s.include(pressurised_tank(), connect={"tank": "p1", "out": "gnd_f"})
    >>> s.state_model().rhs
    (-P_C/(C*Ro) + Qin/C,)
    """
    s = System("pressurised tank")
    s.fluid_capacitance("C", "p")
    s.fluid_resistance("Ro", "p", "out")
    for port, node in (("tank", "p"), ("out", "out"), ("gnd_f", "gnd_f")):
        s.port(port, node)
    return _valued(s, C=C, Ro=Ro)


@checked_arguments
def hydraulic_line(Lf: Value | None = None, Rf: Value | None = None) -> System:
    """A hydraulic line: the fluid's inertance ``Lf`` (``rho l / A``) in
    series with its friction, a linear fluid resistance ``Rf``
    (``8 mu l / (pi r**4)`` for laminar flow).

    =======  ===================  =================  ==================
    element  kind                 nodes              parameter
    =======  ===================  =================  ==================
    ``Lf``   fluid inertance      ``inlet -> m``     ``Lf`` (Pa s^2/m^3)
    ``Rf``   fluid resistance     ``m -> outlet``    ``Rf`` (Pa s/m^3)
    =======  ===================  =================  ==================

    Equations: ``P_in - P_out = Lf dQ/dt + Rf Q``.

    Ports: ``inlet``, ``outlet``.

    Parameters
    ----------
    Lf, Rf : float or str, optional
        Values; None keeps a parameter symbolic.

    Returns
    -------
    System

    Examples
    --------
    >>> import lineargraph as lg
    >>> s = lg.System(); s.pressure_source("Ps", "p0")
    >>> s.include(hydraulic_line(), connect={"inlet": "p0", "outlet": "gnd_f"})
    >>> s.state_model().rhs
    (Ps/Lf - Q_Lf*Rf/Lf,)
    """
    s = System("hydraulic line")
    s.fluid_inertance("Lf", "inlet", "m")
    s.fluid_resistance("Rf", "m", "outlet")
    s.port("inlet", "inlet")
    s.port("outlet", "outlet")
    return _valued(s, Lf=Lf, Rf=Rf)


@checked_arguments
def piston_chamber(A: Value | None = None, C: Value | None = None) -> System:
    """A piston of area ``A`` and the fluid chamber it closes, whose
    compliance (the oil's or gas's compressibility, ``V/beta``) is the fluid
    capacitance ``C``.

    ==========  ====================  =========================  ================
    element     kind                  nodes                      parameter
    ==========  ====================  =========================  ================
    ``piston``  piston                ``(v, gnd_t)``,            ``A`` (m^2)
                                      ``(p, gnd_f)``
    ``C``       fluid capacitance     ``p``                      ``C`` (m^3/Pa)
    ==========  ====================  =========================  ================

    Equations: ``Q = A U`` (the flow the rod's motion displaces), ``F =
    A P`` (the force on the rod), ``C dP/dt = Q_in - A U``.

    Ports: ``rod`` (``v``), ``gnd_t``, ``fluid`` (``p``, the chamber's
    port), ``gnd_f``.

    Parameters
    ----------
    A, C : float or str, optional
        Values; None keeps a parameter symbolic.

    Returns
    -------
    System

    Examples
    --------
    >>> import lineargraph as lg
    >>> s = lg.System(); s.flow_source("Qs", "p"); s.mass("m", "v")
    >>> s.include(piston_chamber(), connect={"rod": "v", "fluid": "p"})
    >>> s.state_model().rhs
    (A*P_C/m, -A*U_m/C + Qs/C)
    """
    s = System("piston and chamber")
    s.piston("piston", ("v", "gnd_t"), ("p", "gnd_f"), "A")
    s.fluid_capacitance("C", "p")
    for port, node in (("rod", "v"), ("gnd_t", "gnd_t"), ("fluid", "p"), ("gnd_f", "gnd_f")):
        s.port(port, node)
    return _valued(s, A=A, C=C)


@checked_arguments
def voice_coil(R: Value | None = None, L: Value | None = None, Bl: Value | None = None,
               m: Value | None = None) -> System:
    """A moving-coil (voice-coil) transducer: the coil's resistance and
    inductance, the force factor ``Bl`` (flux density x wire length) as a
    transformer between the electrical and the translational domain, and
    the moving mass (coil and former).

    =========  ==============  ========================  =============
    element    kind            nodes                     parameter
    =========  ==============  ========================  =============
    ``R``      resistor        ``a -> b``                ``R`` (ohm)
    ``L``      inductor        ``b -> c``                ``L`` (H)
    ``coil``   transformer     ``(c, gnd_e)``,           ``Bl`` (N/A)
                               ``(v, gnd_t)``
    ``m``      mass            ``v``                     ``m`` (kg)
    =========  ==============  ========================  =============

    Equations: ``V = R i + L di/dt + Bl U`` (the back-EMF), ``m dU/dt =
    Bl i - F_load``.

    Ports: ``pos`` (``a``), ``neg`` (``gnd_e``), ``rod`` (``v``), ``gnd_t``.

    Parameters
    ----------
    R, L, Bl, m : float or str, optional
        Values; None keeps a parameter symbolic.

    Returns
    -------
    System

    Examples
    --------
    >>> import lineargraph as lg
    >>> s = lg.System(); s.voltage_source("V", "a")
    >>> s.include(voice_coil(), connect={"pos": "a"})
    >>> s.state_model().rhs
    (-Bl*U_m/L - R*i_L/L + V/L, Bl*i_L/m)
    """
    s = System("voice-coil transducer")
    s.resistor("R", "a", "b")
    s.inductor("L", "b", "c")
    s.transformer("coil", ("c", "gnd_e"), ("v", "gnd_t"), "Bl")  # V = Bl*U, F = Bl*i
    s.mass("m", "v")
    for port, node in (("pos", "a"), ("neg", "gnd_e"), ("rod", "v"), ("gnd_t", "gnd_t")):
        s.port(port, node)
    return _valued(s, R=R, L=L, Bl=Bl, m=m)


@checked_arguments
def thermal_wall(Ra: Value | None = None, C: Value | None = None,
                 Rb: Value | None = None) -> System:
    """A wall as one lumped thermal capacitance ``C`` (``rho c V``) between
    the thermal resistances of its two halves (``d/(2 k A)`` each, with the
    surface film's if wanted).

    =======  =====================  ==================  ============
    element  kind                   nodes               parameter
    =======  =====================  ==================  ============
    ``Ra``   thermal resistance     ``inside -> m``     ``Ra`` (K/W)
    ``C``    thermal capacitance    ``m``               ``C`` (J/K)
    ``Rb``   thermal resistance     ``m -> outside``    ``Rb`` (K/W)
    =======  =====================  ==================  ============

    Equations: ``C dTheta_m/dt = (Theta_in - Theta_m)/Ra - (Theta_m -
    Theta_out)/Rb``; in steady state the wall passes ``(Theta_in -
    Theta_out)/(Ra + Rb)``.

    Ports: ``inside``, ``outside``, ``gnd_th``.

    Parameters
    ----------
    Ra, C, Rb : float or str, optional
        Values; None keeps a parameter symbolic.

    Returns
    -------
    System

    Examples
    --------
    >>> import lineargraph as lg
    >>> s = lg.System(); s.temperature_source("Ti", "h")
    >>> s.include(thermal_wall(), connect={"inside": "h", "outside": "gnd_th"})
    >>> s.state_model().rhs
    (Ti/(C*Ra) + Theta_C*(-Ra - Rb)/(C*Ra*Rb),)
    """
    s = System("thermal wall")
    s.thermal_resistance("Ra", "inside", "m")
    s.thermal_capacitance("C", "m")
    s.thermal_resistance("Rb", "m", "outside")
    for port, node in (("inside", "inside"), ("outside", "outside"), ("gnd_th", "gnd_th")):
        s.port(port, node)
    return _valued(s, Ra=Ra, C=C, Rb=Rb)
