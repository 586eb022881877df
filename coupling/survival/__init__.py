"""Survival of a damaged ship in waves: when it has capsized, what its water did, and the
survivability sweep over sea states.

* ``capsize``: the capsize criterion watched during a run (``CapsizeCriterion``);
* ``outcomes``: a flooding run's record reduced to what a survival study reports - water on
  deck and in the hold against time, the asymptotic mean height of water on deck, heel, time to
  capsize (``flooding_outcomes``);
* ``sweep``: N seeded realisations per significant wave height, their capsize fraction with
  binomial confidence limits and mean asymptotic water height (``sloshroll survival``).
"""
from .capsize import CapsizeCriterion
from .outcomes import OUTCOME_ATTRIBUTES, FloodRecord, flooding_outcomes

__all__ = ["CapsizeCriterion", "FloodRecord", "OUTCOME_ATTRIBUTES", "flooding_outcomes"]
