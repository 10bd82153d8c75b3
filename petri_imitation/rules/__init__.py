"""Execution rules for plans: PNP's ``*if* C *during* A *do* R; ending`` and rules in Python,
each verified (:mod:`petri_imitation.verification`) before it is accepted, and acting as the
executor's interrupts while a plan runs (:mod:`.runtime`). See ``docs/rules.md``, ``docs/plans.md``."""

from .apply import apply_rule, matching_actions
from .errors import RuleError
from .runtime import Firing, Interrupt, Moment, RuleInterrupts
from .syntax import ENDINGS, Rule, parse_rule, parse_rules, read_rules
from .verify import RulesResult, RuleVerdict, add_rules, plan_goal

__all__ = ["ENDINGS", "Firing", "Interrupt", "Moment", "Rule", "RuleError", "RuleInterrupts", "RuleVerdict",
           "RulesResult", "add_rules", "apply_rule", "matching_actions", "parse_rule", "parse_rules", "plan_goal",
           "read_rules"]
