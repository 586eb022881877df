"""coupling.validation: the checks behind ``sloshroll validate`` (``suite``) and the figures they
draw against the published results (``figures``). The long paper-reproduction runs live in the
repository's ``validation/`` folder."""
