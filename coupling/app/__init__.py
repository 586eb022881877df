"""coupling.app: the ``sloshroll`` command line and the hull report, on top of every other layer
(docs/architecture.md). Its modules ``cases``, ``scenario``, ``sweep`` and ``rao`` re-export the
case model (``coupling.case``) and the runs (``coupling.run``) under their former names."""
