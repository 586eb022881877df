"""coupling: the ship and its tank water together.

Sub-packages by concern:

- ``coupling.dynamics``   the coupled time loop, fluid models, forced-tank runs, trust safeguards
- ``coupling.flooding``   compartments, openings and the flooding graph
- ``coupling.app``        cases, scenarios, sweeps, hull report, the command line
- ``coupling.results``    archives, export, plots, animation
- ``coupling.validation`` the ``sloshroll validate`` suite and its figures
"""
