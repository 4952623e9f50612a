"""Energy domains and their power variables.

Each domain names its across variable (measured between two nodes) and its
through variable (flowing through a branch), the letters used to build
branch symbols, their SI units and the name of the domain's default
reference (ground) node.  Mechanical domains use velocity as the across
variable (the mobility analogy of Rowell & Wormley), so a mass is an
across-storage (A-type) element like a capacitor.

Examples
--------
>>> from lineargraph.core.domains import DOMAINS
>>> d = DOMAINS["translational"]
>>> d.across, d.through, d.across_unit, d.through_unit
('velocity', 'force', 'm/s', 'N')
>>> d.across_name("m")
'U_m'
"""

from dataclasses import dataclass

from ..exceptions import ElementError

__all__ = ["Domain", "DOMAINS", "get_domain", "domain_of_ground"]


@dataclass(frozen=True)
class Domain:
    """One energy domain.

    Parameters
    ----------
    name : str
        Key of the domain, e.g. ``"electrical"``.
    across, through : str
        Names of the power variables (``"voltage"``, ``"current"``).
    across_letter, through_letter : str
        Letters that prefix branch symbols (``V_R``, ``i_R``).
    across_unit, through_unit : str
        SI units of the power variables, in a form pint can read.
    ground : str
        Default name of the domain's reference node.
    """

    name: str
    across: str
    through: str
    across_letter: str
    through_letter: str
    across_unit: str
    through_unit: str
    ground: str

    def across_name(self, branch):
        """Name of the across-variable symbol of ``branch``."""
        return f"{self.across_letter}_{branch}"

    def through_name(self, branch):
        """Name of the through-variable symbol of ``branch``."""
        return f"{self.through_letter}_{branch}"


DOMAINS = {
    d.name: d
    for d in (
        Domain("electrical", "voltage", "current", "V", "i", "V", "A", "gnd_e"),
        Domain("translational", "velocity", "force", "U", "F", "m/s", "N", "gnd_t"),
        Domain("rotational", "angular velocity", "torque", "Omega", "T",
               "rad/s", "N*m", "gnd_r"),
        Domain("fluid", "pressure", "volume flow", "P", "Q", "Pa", "m^3/s", "gnd_f"),
        Domain("thermal", "temperature", "heat flow", "Theta", "q", "K", "W", "gnd_th"),
    )
}


def get_domain(name):
    """Return the :class:`Domain` called ``name`` (or ``name`` itself if it
    already is one).

    >>> get_domain("fluid").across_unit
    'Pa'
    """
    if isinstance(name, Domain):
        return name
    try:
        return DOMAINS[name]
    except (KeyError, TypeError):
        raise ElementError(
            f"unknown domain {name!r}; known domains: {', '.join(DOMAINS)}"
        ) from None


def domain_of_ground(node):
    """The domain whose default reference node is called ``node``, or None.

    >>> domain_of_ground("gnd_r").name
    'rotational'
    """
    for d in DOMAINS.values():
        if d.ground == node:
            return d
    return None
