"""Survival of a damaged ship in waves: when it has capsized, what its water did, and the
survivability sweep over sea states.

* ``capsize``: the capsize criterion watched during a run (``CapsizeCriterion``);
* ``outcomes``: a flooding run's record reduced to what a survival study reports - water on
  deck and in the hold against time, the asymptotic mean height of water on deck, heel, time to
  capsize (``flooding_outcomes``);
* ``summary``: a survivability sweep's rows per significant wave height: capsize fraction with
  binomial confidence limits and mean asymptotic water height (the sweep itself, N seeded
  realisations per height, is ``coupling.run.survival``; ``sloshroll survival``);
* ``statistics``: the sweep's critical height Hs_crit (logistic fit, profile-likelihood
  interval) and its Kaplan-Meier survival curves per height.
"""
from .capsize import CapsizeCriterion
from .outcomes import OUTCOME_ATTRIBUTES, FloodRecord, flooding_outcomes

__all__ = ["CapsizeCriterion", "FloodRecord", "OUTCOME_ATTRIBUTES", "flooding_outcomes"]
