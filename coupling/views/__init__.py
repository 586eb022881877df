"""coupling.views: what a user looks at, read from an archive: plots (``plotting``), the
animation of a run (``animation``) and the CSV export (``export``). Above the archive, the case
and the survival summaries; below the command line (docs/architecture.md)."""
