"""What the command line and the library say about a run: one line each, numbers with units,
nothing claimed that the run did not do (the fluid models used, values that apply)."""
import logging

import numpy as np

from ship import PrismaticHull
from ship.strip import _coefficient_table


def test_a_one_frequency_bem_table_says_frequency(caplog):
    hull = PrismaticHull.box(length=40.0, breadth=12.0, depth=5.0)
    with caplog.at_level(logging.INFO, logger="ship.strip"):
        _coefficient_table(hull, 2.0, np.array([1.2345]), 2.5, 1025.0, 9.81, 16)
    messages = [r.getMessage() for r in caplog.records if "solving the BEM" in r.getMessage()]
    assert messages == ["solving the BEM on 1 frequency at draft 2.000 m (once per draft)"]
