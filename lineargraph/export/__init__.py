"""Exports of a derived model to the tools engineers already use.

Every exporter reads one plain description of the model
(:mod:`lineargraph.export.hybrid`: its states, inputs, outputs, parameters
with values and units, and for a system with friction every stick/slip
mode with its event indicators) and writes it in another tool's terms;
none of them derives anything itself.
"""

__all__: list = []  # each exporter adds its entry point here
