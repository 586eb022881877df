"""coupling: the ship and its tank water together.

Sub-packages, one per layer, lowest first (every import points down; docs/architecture.md):

- ``coupling.dynamics``   the coupled time loop, fluid models, forced-tank runs, trust safeguards
- ``coupling.flooding``   compartments, openings and the flooding graph
- ``coupling.case``       the case schema, its checks and parsing, the built-in cases
- ``coupling.results``    the HDF5 archives
- ``coupling.survival``   the capsize criterion, a damaged run's outcomes, the sweep's summary
- ``coupling.run``        where a case becomes a model; decay, scenario, sweeps, RAO, survival
- ``coupling.views``      plots, animation, CSV export
- ``coupling.validation`` the ``sloshroll validate`` suite and its figures
- ``coupling.app``        the command line and the hull report
"""
