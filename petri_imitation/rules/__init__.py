"""Execution rules for plans: PNP's ``*if* C *during* A *do* R; ending`` and rules in Python,
each verified (:mod:`petri_imitation.verification`) before it is accepted. See ``docs/rules.md``."""

from .apply import apply_rule, matching_actions
from .errors import RuleError
from .syntax import ENDINGS, Rule, parse_rule, parse_rules, read_rules
from .verify import RulesResult, RuleVerdict, add_rules, plan_goal

__all__ = ["ENDINGS", "Rule", "RuleError", "RuleVerdict", "RulesResult", "add_rules", "apply_rule",
           "matching_actions", "parse_rule", "parse_rules", "plan_goal", "read_rules"]
