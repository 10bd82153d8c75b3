"""Error recovery while a task net is carried out (thesis chapter 6, and verified learning).

- :mod:`.executor`: the one executor: execution with monitoring, recovery, asking, learning
  and verifying (imitation is this executor with nobody to ask);
- :mod:`.monitor`: a perceived scene against the marking the net expects;
- :mod:`.known`: a known error marking, a plan from it to the goal, the kind of recovery;
- :mod:`.extension`: an unknown error learned from a person's correction (``t3fail``, ``t4``);
- :mod:`.verify`: the checks an extended net passes before it replaces the old one;
  :mod:`.recheck`: a second opinion by temporal logic;
- :mod:`.help`: the interface through which the robot asks a person.

The worlds it runs in are the embodiment's (:mod:`petri_imitation.embodiment`).
"""

from .errors import RecoveryError
from .executor import Event, RecoveringExecutor, RunResult, learn_correction
from .extension import Extension, extend_with_correction, locate_failure, next_transition_id
from .help import CallbackHelp, ConsoleHelp, Correction, HelpProvider, HelpRequest, Person, ScriptedHelp, person_help
from .known import RECOVERY_KINDS, KnownRecovery, classify_recovery, recover_known
from .monitor import MonitorReport, compare
from .verify import CHECKS, Check, VerificationReport, verify_extension

__all__ = [
    "RecoveryError", "Event", "RecoveringExecutor", "RunResult", "learn_correction",
    "Extension", "extend_with_correction", "locate_failure", "next_transition_id",
    "CallbackHelp", "ConsoleHelp", "Correction", "HelpProvider", "HelpRequest", "Person", "ScriptedHelp",
    "person_help", "RECOVERY_KINDS", "KnownRecovery", "classify_recovery", "recover_known",
    "MonitorReport", "compare", "CHECKS", "Check", "VerificationReport", "verify_extension",
]
