"""coupling.app: what a user drives - case files, scenarios (decay, RAO, waves, flooding), sweeps
across processes or a cluster, the hull report, and the ``sloshroll`` command line."""
