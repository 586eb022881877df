"""coupling.run: where a case becomes a model, and the runs: the coupled decay and scenario loops
with their archives, the resumable sweep engine, RAO points and survival realisations.
Above the case, the dynamics, the flooding graph, the archive and the survival criteria; below
the views and the command line (docs/architecture.md)."""
