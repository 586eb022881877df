"""coupling.app: the ``sloshroll`` command line (``cli``) and the hull report (``hull_report``),
on top of every other layer (docs/architecture.md)."""
