"""Units: SI dimensions of every variable and parameter, values with units,
declared units and the dimension checker (``lineargraph check``).

pint is an optional extra (``pip install lineargraph[units]``), imported
only where a value carries a unit.

Examples
--------
>>> from lineargraph import units
>>> units.to_si("99.5 g*cm^2", element="J1", expected="kg*m^2")
9.95e-06
"""

from ..core.quantities import (Dimension, dimension, parameter_dimension, parameter_unit, to_si,
                               ureg, variable_unit)
from ..core.quantities import dimension_of
from .dimensions import (Finding, check_dimensions, declare, declared_units,
                         unit_table)
from .report import CheckReport, check

__all__ = ["ureg", "Dimension", "dimension", "variable_unit", "parameter_unit",
           "parameter_dimension", "to_si", "dimension_of", "declare", "declared_units",
           "Finding", "unit_table", "check_dimensions", "CheckReport", "check"]
