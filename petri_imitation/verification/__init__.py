"""Verified change of a net: may an extended net replace the one in use?

One implementation serves the recovery subnets a robot learns from a person
(:func:`petri_imitation.recovery.verify_extension`) and the execution rules added to a plan
(:mod:`petri_imitation.rules`). It sits on the net layers only.
"""

from ._extends import Extends, semiflows_extend
from .extension import CHECKS, Check, VerificationError, VerificationReport, verify_extension

__all__ = ["CHECKS", "Check", "Extends", "VerificationError", "VerificationReport", "semiflows_extend",
           "verify_extension"]
