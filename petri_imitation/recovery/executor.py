"""The one executor: carry a task net out in a world, monitoring, recovering, asking, learning, verifying.

Imitation is this executor with nobody to ask (``helper=None``): the robot plans a shortest
firing sequence to the goal (:func:`petri_imitation.task.planning.plan_to_goal`), turns its
first transition into actions from what it perceives (:func:`petri_imitation.task.targets.plan_actions`),
has its body carry them out, and compares what it perceives next with the marking the net
expects (:mod:`.monitor`). Everything the robot knows comes from its perception: each look
takes frames from the world's sensor until the perception reports the scene still (or
``settle_s`` of world time passed); a look that does not match is looked at again, up to
``reperceive`` times, so that one noisy look is not taken for an error. Then:

- a known error marking (:mod:`.known`) is recovered by a new plan from it (learned
  corrections first);
- an unknown one (a state with no place, a block not seen, a marking the net cannot reach,
  or one from which the goal cannot be reached) is shown to the :class:`~.help.HelpProvider`;
  the person's correction extends the net (:mod:`.extension`), and the extension replaces the
  net only when :func:`~.verify.verify_extension` accepts it. A refused extension is reported
  with its reasons and the person is asked again (``max_asks`` in all); then the robot stops
  safely. The next time the same error happens the net knows it: the robot recovers alone
  with the learned correction (thesis figure 6.7).

Execution rules (:mod:`petri_imitation.rules.runtime`) act as interrupts (``interrupts``): after
each action the executor shows each interrupt the moment (the perceived and the expected marking,
the body's outcome); a rule that fires ends the plan safely (``fail_plan``) or brings the blocks
to the marking before the action (``restart_action``), the one the action should have made
(``skip_action``) or the run's start (``restart_plan``): by a new plan when every block is in a
state the net knows, else by a recovery subnet (the interrupt as the failing outcome, the robot's
own correction to the ending's marking) that replaces the net only when
:func:`~.verify.verify_extension` accepts it. With ``failed_actions="recover"`` an action the
body could not carry out (a missed grasp, a goal the controller aborted) is the failing outcome
of its transition: the robot looks, and recovery takes over as for any other error.

The executor never reads the world's true state: scoring code does, after the run
(:func:`petri_imitation.experiments.scoring.score_run` sets :attr:`RunResult.world_at_goal`).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

from ..embodiment.protocols import Embodiment, Frame, Outcome, Percept, Perception
from ..petrinet.errors import PetriNetError
from ..petrinet.marking import Marking
from ..petrinet.net import PetriNet
from ..rules.runtime import Firing, Interrupt, Moment
from ..states import ObjectState
from ..task.planning import plan_to_goal
from ..task.targets import plan_actions
from ..task.tasknet import TaskNet
from .errors import RecoveryError
from .extension import Extension, extend_with_correction
from .help import Correction, HelpProvider, HelpRequest
from .known import recover_known
from .monitor import MonitorReport, compare
from .verify import VerificationReport, verify_extension

__all__ = ["Event", "RunResult", "RecoveringExecutor", "learn_correction", "FAILED_ACTIONS"]

#: What an action the body could not carry out does: stop the run, or start recovery.
FAILED_ACTIONS = ("stop", "recover")


@dataclass(frozen=True)
class Event:
    """Something that happened during a run: ``kind``, after ``action`` actions, the ``transition``, details."""

    action: int
    kind: str
    transition: str | None = None
    detail: dict[str, Any] = field(default_factory=dict)

    def to_dict(self) -> dict[str, Any]:
        return {"action": self.action, "kind": self.kind, "transition": self.transition, **self.detail}


@dataclass
class RunResult:
    """The outcome of one run.

    ``reached_goal``: the robot perceives the goal marking; ``world_at_goal``: the world's true
    scene is the goal scene (set by scoring code after the run; None when not scored); ``reason``: why it stopped;
    ``task``: the task net it ended with (grown by accepted extensions); ``fired``: transitions
    in order; ``start``/``final``: the perceived markings (marked places only); ``outcomes``:
    what the body reported for each action; ``world``: the world's kind.
    """

    reached_goal: bool
    reason: str
    task: TaskNet
    fired: list[str]
    events: list[Event]
    extensions: list[tuple[Extension, VerificationReport]]
    asked: int
    start: dict[str, int] = field(default_factory=dict)
    final: dict[str, int] = field(default_factory=dict)
    outcomes: list[dict[str, Any]] = field(default_factory=list)
    world: str = ""
    world_at_goal: bool | None = None
    looks: list[tuple[Frame, Percept]] = field(default_factory=list, repr=False)
    """The frame and percept of every settled look, in order (what the robot saw when it decided)."""

    @property
    def net(self) -> PetriNet:
        """The net the run ended with."""
        return self.task.net

    @property
    def goal(self) -> Marking:
        """The goal marking of :attr:`net`."""
        return self.task.goal_marking

    def count(self, kind: str) -> int:
        """How many events of ``kind`` happened."""
        return sum(e.kind == kind for e in self.events)

    @property
    def taught(self) -> int:
        """Extensions accepted in this run."""
        return sum(report.accepted for _, report in self.extensions)

    @property
    def deviations(self) -> int:
        """Steps whose perceived marking was not the one the net predicted."""
        return self.count("known_error") + self.count("unknown_error")

    def to_dict(self) -> dict[str, Any]:
        return {"reached_goal": self.reached_goal, "world_at_goal": self.world_at_goal, "reason": self.reason,
                "world": self.world, "fired": self.fired, "start": self.start, "final": self.final,
                "asked": self.asked, "taught": self.taught, "refused": len(self.extensions) - self.taught,
                "deviations": self.deviations, "events": [e.to_dict() for e in self.events],
                "outcomes": self.outcomes, "places": len(self.net.place_ids),
                "transitions": len(self.net.transition_ids)}


class RecoveringExecutor:
    """Execute a task net in a world with error recovery (module docstring).

    Parameters
    ----------
    task : TaskNet
        The task net (object-state places, one token per block, goal, learned positions); not
        changed: a grown net is returned in the result.
    helper : HelpProvider or None
        Who to ask about unknown errors (None: imitation; stop at the first unknown error).
    max_actions : int
        Transitions fired at most, corrections included (default: twice the net's transitions + 2).
    max_asks : int
        Requests for help per unknown error before stopping.
    reperceive : int
        Extra looks at a scene that does not match, to tell noise from an error.
    settle_s : float
        Longest world time to wait for the perception to report the scene still, s.
    look_every_s : float
        World time between frames while waiting for stillness, s (the camera's 6 fps).
    dt_s : float
        Time step of the planned paths, s (the physical world's step).
    max_states : int
        State limit of each exploration.
    interrupts : sequence of Interrupt
        Execution rules checked after each action (:mod:`petri_imitation.rules.runtime`).
    failed_actions : str
        ``"stop"``: an action the body could not carry out stops the run; ``"recover"``: it is the
        failing outcome of its transition and recovery takes over.
    """

    def __init__(self, task: TaskNet, *, helper: HelpProvider | None = None, max_actions: int | None = None,
                 max_asks: int = 3, reperceive: int = 2, settle_s: float = 3.0, look_every_s: float = 1 / 6,
                 dt_s: float = 1 / 120, max_states: int = 100_000, interrupts: Sequence[Interrupt] = (),
                 failed_actions: str = "stop") -> None:
        self.task = task
        self.helper = helper
        self.max_actions = 2 * task.net.n_transitions + 2 if max_actions is None else max_actions
        self.max_asks = max_asks
        self.reperceive = reperceive
        self.settle_s = settle_s
        self.look_every_s = look_every_s
        self.dt_s = dt_s
        self.max_states = max_states
        self.interrupts = tuple(interrupts)
        self.failed_actions = failed_actions

    def run(self, world: Embodiment, perception: Perception) -> RunResult:
        """Carry the task out in ``world``, perceived through ``perception``, until the goal or a stop."""
        if self.max_actions < 1 or self.max_asks < 1 or self.reperceive < 0:
            raise RecoveryError("max_actions and max_asks must be at least 1, reperceive at least 0")
        if not (self.settle_s >= 0 and self.look_every_s > 0 and self.dt_s > 0):
            raise RecoveryError("settle_s must be >= 0, look_every_s and dt_s positive")
        if self.failed_actions not in FAILED_ACTIONS:
            raise RecoveryError(f"failed_actions must be one of {', '.join(FAILED_ACTIONS)}, "
                                f"not {self.failed_actions!r}")
        return _Run(self, world, perception).go()


class _Run:
    """The state of one run."""

    def __init__(self, ex: RecoveringExecutor, world: Embodiment, perception: Perception) -> None:
        self.ex, self.world, self.perception = ex, world, perception
        self.task = ex.task
        self.events: list[Event] = []
        self.fired: list[str] = []
        self.outcomes: list[dict[str, Any]] = []
        self.extensions: list[tuple[Extension, VerificationReport]] = []
        self.asked = 0
        self.history: list[Marking] = []
        self.plan: list[str] = []
        self.percept: Percept | None = None
        self.looks: list[tuple[Frame, Percept]] = []
        self.last_seen: dict[str, ObjectState] = {}
        self.stop_reason = ""

    # -------------------------------------------------------------- helpers
    @property
    def goal(self) -> Marking:
        return self.task.goal_marking

    def note(self, kind: str, transition: str | None = None, **detail: Any) -> None:
        self.events.append(Event(len(self.fired), kind, transition, detail))

    def result(self, reached: bool, reason: str) -> RunResult:
        self.note("goal" if reached else "stopped", reason=reason)
        final = dict(self.history[-1].named()) if self.history else {}
        start = dict(self.history[0].named()) if self.history else {}
        return RunResult(reached, reason, self.task, self.fired, self.events, self.extensions, self.asked,
                         start, final, self.outcomes, self.world.kind, looks=self.looks)

    def look(self) -> dict[str, ObjectState]:
        """Frames until the perception says all is still (or ``settle_s`` passed); the scene then."""
        waited = 0.0
        frame = self.world.sensor.frame()
        percept = self.perception.perceive(frame)
        while not percept.still and waited < self.ex.settle_s:
            self.world.wait(self.ex.look_every_s)
            waited += self.ex.look_every_s
            frame = self.world.sensor.frame()
            percept = self.perception.perceive(frame)
        self.percept = percept
        self.looks.append((frame, percept))
        return self.believed(percept)

    def believed(self, percept: Percept) -> dict[str, ObjectState]:
        """The scene the robot believes in: what it sees, and each hidden block it has seen before in
        its last seen state at an unknown location ``"?"`` (a block hidden by another is not gone)."""
        scene = percept.scene
        for block in percept.hidden:
            last = self.last_seen.get(block)
            if block not in scene and last is not None:
                scene[block] = ObjectState(block, "?", last.support, last.aligned)
        self.last_seen.update({b: s for b, s in scene.items() if s.location != "?"})
        return scene

    def replan(self, start: Marking) -> bool:
        plan = self.task.plan(start, max_states=self.ex.max_states)
        self.plan = plan or []
        return plan is not None

    def nominal(self) -> list[Marking]:
        run = list(self.history)
        for t in self.plan:
            run.append(self.task.net.fire(run[-1], t))
        return run

    # -------------------------------------------------------------- the loop
    def start(self) -> bool:
        """Look until the start is known (or ``reperceive`` extra looks), else learn it; False to stop."""
        first = self.task.read(self.look())
        for _ in range(self.ex.reperceive):
            if first.known and self.replan(first.marking):
                break
            first = self.task.read(self.look())
        self.history = [first.marking]
        if first.known and self.replan(first.marking):
            return True
        return self.learn(compare(self.task, self.goal, self.believed(self.percept) if self.percept else {}, None),
                          None, None)

    def go(self) -> RunResult:
        if not self.start():
            return self.result(False, self.stop_reason)
        while True:
            marking = self.history[-1]
            if marking == self.goal:
                return self.result(True, "goal reached")
            if len(self.fired) >= self.ex.max_actions:
                return self.result(False, f"max_actions={self.ex.max_actions} reached")
            if not self.step(marking, self.plan[0]):
                return self.result(False, self.stop_reason)

    def step(self, marking: Marking, t: str) -> bool:
        """Fire ``t``: act, monitor, then take a fired rule or recover; False when the robot stops."""
        expected = self.task.net.fire(marking, t)
        failure = self.act(t)
        if failure is not None and self.ex.failed_actions == "stop" and not self.ex.interrupts:
            self.stop_reason = failure
            return False
        if failure is not None:
            self.note("action_failed", t, cause=failure)
        report = self.monitor(expected, t)
        firing = self.interrupted(report, t, failure)
        if firing is not None:
            return self.take_rule(firing, report, marking, t)
        if failure is not None and self.ex.failed_actions == "stop":
            self.stop_reason = failure
            return False
        if report.ok:
            self.history.append(expected)
            self.plan.pop(0)
            return True
        return self.recover(report, marking, t)

    def act(self, t: str) -> str | None:
        """Carry ``t`` out in the world; the reason when the body could not (grasp missed, no path)."""
        self.fired.append(t)
        self.note("fired", t)
        assert self.percept is not None
        try:
            actions = plan_actions(self.task, t, self.percept, dt_s=self.ex.dt_s)
        except PetriNetError as exc:
            return f"{t} could not be planned from what the robot sees: {exc}"
        for action in actions:
            outcome: Outcome = self.world.body.carry(action)
            self.outcomes.append({"transition": t, "block": action.block, "ok": outcome.ok, "cause": outcome.cause,
                                  **dict(outcome.detail)})
            if not outcome.ok:
                return f"{t} could not be carried out: {outcome.cause}"
        return None

    def monitor(self, expected: Marking, transition: str) -> MonitorReport:
        looks = [self.look()]
        report = compare(self.task, expected, looks[0], transition)
        while not report.ok and len(looks) <= self.ex.reperceive:
            again = self.look()
            if again == looks[-1]:
                break
            looks.append(again)
            report = compare(self.task, expected, again, transition)
        if len(looks) > 1:
            self.note("perception_noise", transition, looks=len(looks))
        return report

    def recover(self, report: MonitorReport, before: Marking, failed: str) -> bool:
        """Known error: new plan; unknown: learn. False when the robot stops."""
        if not report.unknown and not report.unseen:
            known = recover_known(self.task.net, report.observed, self.goal, nominal=self.nominal(),
                                  step=len(self.history) - 1, max_states=self.ex.max_states)
            if known.known:
                self.note("known_error", failed, recovery=known.kind, plan=known.plan,
                          missing=list(report.missing), unexpected=list(report.unexpected))
                self.history.append(report.observed)
                self.plan = list(known.plan or [])
                return True
        self.note("unknown_error", failed, failure=report.describe(),
                  unknown=[s.place_id() for s in report.unknown], unseen=list(report.unseen))
        return self.learn(report, before, failed)

    # -------------------------------------------------------------- execution rules
    def interrupted(self, report: MonitorReport, t: str, failure: str | None) -> Firing | None:
        """The first interrupt that fires after ``t`` (None when none does or there are none)."""
        if not self.ex.interrupts:
            return None
        net = self.task.net
        names = (t, *(str(n) for n in net.transition(t).meta.get("pnp", ())))
        moment = Moment(t, names, frozenset(p for p, n in report.observed.named().items() if n),
                        frozenset(p for p, n in report.expected.named().items() if n), frozenset(net.place_ids),
                        tuple(s.place_id() for s in report.unknown), tuple(report.unseen), failure is not None,
                        failure)
        for interrupt in self.ex.interrupts:
            firing = interrupt.during(moment)
            if firing is not None:
                self.note("interrupt", t, rule=firing.rule, number=firing.number, ending=firing.ending,
                          failure=report.describe())
                return firing
        return None

    def take_rule(self, firing: Firing, report: MonitorReport, before: Marking, t: str) -> bool:
        """Take a fired rule's ending (module docstring); False when the robot stops."""
        name = f"rule {firing.number} ({firing.rule})"
        if firing.ending == "fail_plan":
            self.stop_reason = f"{name} ended the plan: fail_plan"
            return False
        target = {"restart_action": before, "skip_action": report.expected,
                  "restart_plan": self.history[0]}[firing.ending]
        if report.unseen:
            self.stop_reason = f"{name}: {', '.join(report.unseen)} not seen; the robot cannot bring it back"
            return False
        net = self.task.net
        if not report.unknown:
            there = plan_to_goal(net, report.observed, target, max_states=self.ex.max_states)
            rest = self.task.plan(target, max_states=self.ex.max_states)
            if there is None or rest is None:
                self.stop_reason = f"{name}: no plan from the perceived marking through the {firing.ending} marking"
                return False
            self.history.append(report.observed)
            self.plan = there + rest
            self.note("rule_recovery", t, rule=firing.rule, ending=firing.ending, plan=list(self.plan))
            return True
        error_scene = self.believed(self.percept) if self.percept is not None else {}
        motion = net.transition(t).meta.get("motion")  # the robot puts the blocks right as it does the action
        refused = self.try_extension(error_scene, self.task.scene(target), before, t, motion, robot_corrects=True)
        if refused is not None:
            self.stop_reason = f"{name}: its recovery was refused: {refused}"
            return False
        ext = self.extensions[-1][0]
        self.task.net.transition(ext.correction).meta["rule"] = firing.rule
        self.note("rule_recovery", t, rule=firing.rule, ending=firing.ending, correction=ext.correction,
                  plan=list(self.plan))
        return True

    # -------------------------------------------------------------- learning
    def learn(self, report: MonitorReport, before: Marking | None, failed: str | None) -> bool:
        """Ask for a correction, extend, verify; True when an accepted extension lets the run go on."""
        error_scene = self.believed(self.percept) if self.percept is not None else {}
        refused: list[str] = []
        for _ in range(self.ex.max_asks):
            if self.ex.helper is None:
                self.stop_reason = f"unknown error and nobody to ask: {report.describe()}"
                return False
            request = HelpRequest(failed, report.expected, error_scene, report.describe(), tuple(refused),
                                  self.task.scene(report.expected))
            self.asked += 1
            self.note("asked", failed)
            try:
                correction = self.ex.helper.ask(request)
            except PetriNetError as exc:
                self.stop_reason = f"the correction could not be carried out: {exc}"
                return False
            if correction is None:
                self.stop_reason = "unknown error and no help came: stopped safely"
                return False
            fixed = self.look() if correction.scene is None else dict(correction.scene)
            verdict = self.try_extension(error_scene, fixed, before, failed, self.watched_motion(correction))
            if verdict is None:
                return True
            refused.append(verdict)
        self.stop_reason = "every correction shown was refused: stopped safely"
        return False

    def watched_motion(self, correction: Correction) -> Any:
        """The correction's motion as the robot watched it (a DMP of the moved block's perceived path),
        or the helper's record when the robot did not watch or saw no motion."""
        if not correction.frames or not hasattr(self.perception, "learn_frames"):
            return correction.motion
        from ..task.watch import model_correction

        try:
            motion = model_correction(correction.frames, self.perception)  # type: ignore[arg-type]
        except PetriNetError as exc:
            self.note("correction_not_modelled", reason=str(exc))
            return correction.motion
        self.note("correction_watched", block=motion["block"], frames=len(correction.frames))
        return motion

    def try_extension(self, error_scene: dict[str, ObjectState], fixed: dict[str, ObjectState],
                      before: Marking | None, failed: str | None, motion: Any, *,
                      robot_corrects: bool = False) -> str | None:
        """None when the extension was accepted and the run can go on, else the refusal's reason.

        ``robot_corrects``: the world is still in the error (an execution rule's recovery): the plan
        starts at the error marking, with the correction, instead of at the corrected marking."""
        net = self.task.net
        try:
            ext = extend_with_correction(net, error_scene, fixed, failed=failed, before=before, motion=motion)
        except PetriNetError as exc:
            self.note("extension_refused", failed, reasons=[str(exc)])
            return str(exc)
        report = verify_extension(net, ext.net, self.goal, ext.error, max_states=self.ex.max_states)
        self.extensions.append((ext, report))
        if not report.accepted:
            self.note("extension_refused", failed, reasons=report.reasons, correction=ext.correction)
            return "; ".join(report.reasons)
        self.task = self.task.with_net(ext.net)
        self.note("extension_accepted", failed, failure=ext.failure, correction=ext.correction,
                  new_places=ext.new_places)
        if robot_corrects:
            self.history.append(ext.error)
            return None if self.replan(ext.error) else "no plan to the goal from the error through the correction"
        self.history.extend([ext.error, ext.target])
        if not self.replan(ext.target):
            return "no plan to the goal from the corrected scene"
        return None


def learn_correction(task: TaskNet, error_scene: dict[str, ObjectState], corrected_scene: dict[str, ObjectState], *,
                     motion: Any = None, max_states: int = 100_000) -> tuple[TaskNet, Extension, VerificationReport]:
    """Learn a correction shown as a separate demonstration, outside any run.

    The failed action and the marking before it are found from the net's object states
    (:func:`~.extension.locate_failure`); the extension is verified. Returns the task to use
    from now on (over the extended net when accepted, ``task`` itself when refused), the
    extension and its report.
    """
    ext = extend_with_correction(task.net, dict(error_scene), dict(corrected_scene), motion=motion)
    report = verify_extension(task.net, ext.net, task.goal_marking, ext.error, max_states=max_states)
    return (task.with_net(ext.net) if report.accepted else task), ext, report
