"""The product's chain as reusable stages: table → laser → perception → proposals → answers
→ execution (SPEC §1).

Every front end joins the same stages: ``intent demo`` and ``intent e2e-eval`` run them
once per trial, the confirmation page (``intent serve``) and the ROS 2 nodes run them one
user action at a time. Each stage is a function or a small object with no hidden state
between stages; the caller owns the world, the perceiver, the reasoner and the executor.

* :func:`build_world` — the MuJoCo table with the Jaco, the pointed objects placed first
  (their placements do not depend on the distractors), the liquid of a pour;
* :func:`laser_frames` — the seated user's camera (``user_view``) with the laser dwelling
  on each pointed object in turn;
* :func:`new_perceiver`, :func:`perceive` — the shipped networks turn frames into the
  SPEC §8 scene, objects in the order the laser dwelled on them;
* :class:`Proposals` — the fused ranking of a scene, proposed one at a time; a yes is
  learned (and saved to the profile) through :meth:`intent.Reasoner.feedback`;
* :func:`simulated_answers` — the simulated user of SPEC §6.2: yes to its wish for the
  objects it pointed at, no to every other proposal;
* :func:`second_object_needed`, :func:`complete` — a yes to a single-object task whose
  sequence leaves a role unfilled (a single mug's pourIn: pour into it from what?) asks the
  user to point at a second object and goes on with the pair task
  (``logic/second_object.pl``, :mod:`intent.harness.second_object`);
* :func:`expected_candidate`, :func:`liquid_for` — what the rule base does for a wish on
  the objects with their default parts (a perfect perception), and the liquid a world
  staged for it holds (``logic/staging.pl``);
* :func:`execute` — the accepted steps on the Jaco, one at a time, each with its check.
"""
from __future__ import annotations

import time
from dataclasses import dataclass, field
from typing import Callable, Sequence

CAMERA = "user_view"        # the frames perception sees: the seated user's eyes
FRAMES_PER_TARGET = 8       # laser frames per pointed object (the dwell needs 5, at 10 fps)
LIQUID_DROPS = 12           # drops in a container a staged pour empties (as robot-eval's rows)


def build_world(pointed: Sequence[str], others: Sequence[str] = (), seed: int = 0,
                liquid: dict[str, int] | None = None):
    """(world, liquids): ``pointed`` then ``others`` on the table (placements seeded), with
    ``liquid = {container: drops}`` built in (:mod:`robot.liquid`)."""
    from robot import liquid as L

    return L.build_world(tuple(pointed) + tuple(others), liquid=dict(liquid or {}),
                         seed=seed, arm=True)


def laser_frames(world, objects: Sequence[str], seed: int = 0,
                 frames_per_target: int = FRAMES_PER_TARGET, attempt: int = 0) -> list:
    """The user's view (RGB frames) with the laser dwelling on each of ``objects`` in turn;
    ``attempt`` draws a new wobble of the hand for the same seed."""
    from perception import synth

    return synth.laser_frames(world, list(objects), seed=seed,
                              frames_per_target=frames_per_target, attempt=attempt)


def visible_fractions(world, objects: Sequence[str]) -> dict[str, float]:
    """{object: the share of it the user's camera sees}: the rest is hidden behind the arm
    or another object."""
    from perception import synth

    return synth.visible_fractions(world, list(objects))


def new_perceiver(rulebase, weights=None, threads: int = 1, predictor=None,
                  refused: Sequence[str] = ()):
    """A fresh :class:`perception.pipeline.Perceiver` (an empty dwell history) over the
    shipped networks (or ``weights``, or an already loaded ``predictor``), restricted to the
    rule base's default parts of each object, with the object names the user ``refused``
    for this pointing ruled out."""
    from perception.pipeline import Perceiver
    from perception.predictor import Predictor

    predictor = predictor if predictor is not None else Predictor(weights, threads=threads)
    return Perceiver(predictor, allowed_parts=rulebase.default_parts, refused=refused)


@dataclass
class Perception:
    """What perception made of a pointing: the scene and how it got there."""

    scene: dict                        # SPEC §8 scene JSON, attention order
    frames: list                       # the RGB frames it saw
    log: list[dict]                    # per frame: spot, pointed, selected
    selection_frames: dict[str, int]   # object -> index of the frame that selected it
    seconds: float                     # Perceiver.observe time over all frames

    @property
    def fps(self) -> float:
        return len(self.frames) / self.seconds if self.seconds > 0 else float("nan")

    @property
    def selected(self) -> tuple[str, ...]:
        return tuple(o["name"] for o in self.scene["objects"])


def true_perception(world, targets: Sequence[str], seed: int = 0, attempt: int = 0,
                    refused: Sequence[str] = ()) -> Perception:
    """A perception stage that sees exactly the objects pointed at, in order, each with
    the parts the ontology gives it (no frames): what the chain does after perception."""
    return Perception({"objects": [{"name": t, "confidence": 1.0} for t in targets]},
                      [], [], {}, 0.0)


def perceive(frames: Sequence, perceiver) -> Perception:
    """Feed ``frames`` to ``perceiver`` one by one, timing each, and read its scene."""
    log, selected_at, seconds = [], {}, 0.0
    for k, frame in enumerate(frames):
        start = time.perf_counter()
        result = perceiver.observe(frame)
        seconds += time.perf_counter() - start
        spot = result.reading.spot
        log.append({"frame": k, "laser": result.reading.status,
                    "spot": None if spot is None else [round(spot.x, 1), round(spot.y, 1)],
                    "pointed": result.pointed, "selected": result.selected})
        if result.selected is not None:
            selected_at[result.selected] = k
    return Perception(perceiver.scene(), list(frames), log, selected_at, seconds)


def point(perceive: Callable[[int, tuple[str, ...]], Perception], targets: Sequence[str],
          attempts: int, ruled_out: Sequence[str] = ()
          ) -> tuple[Perception, list[tuple[str, ...]]]:
    """The user points at ``targets`` until perception selects exactly them, at most
    ``attempts`` times: ``perceive(attempt, refused) -> Perception``.

    After each pointing the robot shows what it selected. The user refuses every name it
    shows that was not pointed at ("not the remote") and points again, and the refused
    names are ruled out of the next readings (:class:`perception.pipeline.Perceiver`'s
    ``refused``): a hammer the network reads as a remote is named by its next most likely
    class. ``ruled_out``: names no reading may give from the first pointing on — what the
    robot knows cannot be meant (asked for a container to pour from, it rules out every
    object that is none). Returns (the last pointing's perception, what each pointing
    selected).
    """
    targets = tuple(targets)
    seen, shown, refused = None, [], list(dict.fromkeys(ruled_out))
    for attempt in range(attempts):
        seen = perceive(attempt, tuple(refused))
        shown.append(seen.selected)
        if seen.selected == targets:
            break
        refused += [n for n in seen.selected if n not in targets and n not in refused]
    return seen, shown


@dataclass
class Proposals:
    """The fused proposals for one scene, asked one at a time, best first.

    ``current`` is the proposal awaiting the user's answer (None once one was accepted or
    every one refused). :meth:`answer` records a yes or a no; a yes teaches the reasoner's
    habit learner (and saves its profile, if it has one).
    """

    reasoner: object
    scene: object                      # intent.scene.Scene
    candidates: list[dict]
    unsure: bool
    answers: list[dict] = field(default_factory=list)
    accepted: dict | None = None
    learned: dict | None = None        # Reasoner.feedback's report of the yes

    @classmethod
    def rank(cls, reasoner, scene) -> "Proposals":
        """Rank ``scene`` (a dict in SPEC §8 form or a Scene). Bad scenes raise the
        reasoner's one-line errors (SceneError, RuleBaseError)."""
        scene = reasoner.scene(scene)
        candidates = reasoner.rank(scene)
        return cls(reasoner, scene, candidates, reasoner.unsure(candidates))

    @property
    def current(self) -> dict | None:
        if self.accepted is not None or len(self.answers) >= len(self.candidates):
            return None
        return self.candidates[len(self.answers)]

    @property
    def refused(self) -> list[dict]:
        return self.candidates[:len(self.answers) - (self.accepted is not None)]

    @property
    def finished(self) -> bool:
        return self.current is None

    def answer(self, yes: bool) -> dict | None:
        """The user's answer to :attr:`current`; returns the next proposal (None when the
        yes ended the round or nothing is left). Answering with nothing pending is a
        ``ValueError``."""
        cand = self.current
        if cand is None:
            raise ValueError("no proposal is waiting for an answer")
        self.answers.append({"rank": cand["rank"], "task": cand["task"], "rule": cand["rule"],
                             "answer": "y" if yes else "n"})
        if yes:
            refused = self.candidates[:len(self.answers) - 1]
            self.accepted = cand
            self.learned = self.reasoner.feedback(self.scene, cand, refused=refused)
        return self.current


def wants(intent: str, pointed: Sequence[str]) -> Callable[[dict], bool]:
    """The simulated user's answer to a proposal: yes to the task it wants for the objects
    it pointed at, in that order (SPEC §6.2)."""
    pointed = tuple(pointed)
    return lambda cand: cand["task"] == intent and tuple(cand["objects"]) == pointed


def simulated_answers(candidates: list[dict], attend: tuple[str, ...], intent: str
                      ) -> tuple[dict | None, list[dict]]:
    """The simulated user over a ranked list, without learning: (accepted, the answers)."""
    yes = wants(intent, attend)
    answers = []
    for cand in candidates:
        answers.append({"rank": cand["rank"], "task": cand["task"], "rule": cand["rule"],
                        "answer": "y" if yes(cand) else "n"})
        if yes(cand):
            return cand, answers
    return None, answers


def expected_candidate(reasoner, objects: Sequence[str], task: str) -> dict | None:
    """The fused candidate of ``task`` for ``objects`` (attention order) with the rule
    base's default parts — what the chain proposes when perception is perfect — or None
    when the rule base gives that wish no sequence."""
    objects = tuple(objects)
    scene = {"objects": [{"name": o} for o in objects]}
    return next((c for c in reasoner.rank(scene)
                 if c["task"] == task and tuple(c["objects"]) == objects), None)


def liquid_for(rulebase, steps: Sequence[dict], drops: int = LIQUID_DROPS) -> dict[str, int]:
    """``{container: drops}`` for a world staged for ``steps`` (``logic/staging.pl``): the
    object of every step whose action pours (``pours/1``) holds ``drops``, and so does the
    target of every step whose action scoops (``scoops/1``) from a part liquid fills
    (``liquid_part/1``)."""
    from intent.harness.second_object import ground_facts

    def facts(functor):
        return {args[0] for _, args in ground_facts(rulebase, functor, 1)}
    pouring, scooping, filled = facts("pours"), facts("scoops"), facts("liquid_part")
    liquid: dict[str, int] = {}
    for s in steps:
        target = s.get("target") or {}
        if s["action"] in pouring:
            liquid.setdefault(s["object"], drops)
        elif s["action"] in scooping and target.get("part") in filled:
            liquid.setdefault(target["object"], drops)
    return liquid


def fixed_object_moved(rulebase, catalogue, steps: Sequence[dict]) -> str | None:
    """Why a step of ``steps`` cannot run because it must move an object the robot world
    fixes in place (``moves/1`` of ``logic/staging.pl``; ``catalogue``'s asset placement
    ``fixed``), or None."""
    from intent.harness.demo.summary import step_label
    from intent.harness.second_object import ground_facts

    moving = {args[0] for _, args in ground_facts(rulebase, "moves", 1)}
    for step in steps:
        asset = catalogue.get(step["object"])
        if step["action"] in moving and asset is not None and asset.placement == "fixed":
            return (f"{step_label(step)} must move {step['object']}, which the robot world "
                    f"fixes in place (its asset's placement is fixed)")
    return None


def second_object_needed(rulebase, candidate: dict | None):
    """The :class:`~intent.harness.second_object.Need` of an accepted candidate (a
    single-object task that needs a second object), or None."""
    from intent.harness.second_object import need_of
    if candidate is None:
        return None
    return need_of(rulebase, candidate["task"], candidate["objects"])


def complete(reasoner, need, first: dict, second: dict) -> tuple[dict, dict | None]:
    """(the pair scene, its candidate of the need's pair task or None): the object dicts of
    the first pointing (``first``) and of the second (``second``), in the pair's attention
    order (:meth:`Need.pair`), ranked by ``reasoner``."""
    pair = need.pair(second["name"])
    by_name = {first["name"]: first, second["name"]: second}
    scene = {"objects": [by_name[o] for o in pair]}
    candidate = next((c for c in reasoner.rank(scene)
                      if c["task"] == need.rule.pair_task and tuple(c["objects"]) == pair),
                     None)
    return scene, candidate


def execute(executor, steps: list[dict], on_step: Callable | None = None
            ) -> tuple[list[dict], float]:
    """Run ``steps`` (SPEC §8 step dicts) one at a time on ``executor``
    (:class:`robot.executor.Executor`); a step after a failed one is not run.
    ``on_step(index, step, result)`` is called after each step that ran (a picture, a
    message). Returns (one result per step, wall seconds spent executing)."""
    results, failed_at = [], None
    before = executor.wall_time
    for i, step in enumerate(steps, start=1):
        if failed_at is not None:
            results.append({"action": step["action"], "success": False,
                            "reason": f"not run: step {failed_at} failed"})
            continue
        result = executor.run([step])[0]
        results.append(result)
        if not result["success"]:
            failed_at = i
        if on_step is not None:
            on_step(i, step, result)
    return results, executor.wall_time - before


__all__ = ["CAMERA", "FRAMES_PER_TARGET", "LIQUID_DROPS", "build_world", "laser_frames",
           "true_perception", "new_perceiver", "Perception", "perceive", "point", "Proposals",
           "wants", "simulated_answers", "expected_candidate", "liquid_for", "fixed_object_moved",
           "second_object_needed", "complete", "execute"]
