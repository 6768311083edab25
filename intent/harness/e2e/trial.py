"""One trial of the whole chain on one row: stage, point, perceive, propose, ask for a
second object if the yes needs one, execute — and say where it broke.

The chain's stages are :mod:`intent.harness.chain`'s; this module only joins them for a
simulated user who wants the row's task for the objects it pointed at and refuses every
other proposal (SPEC §6.2), and classifies the outcome (:mod:`.stages`).

Cost per trial is kept down by sharing what does not change between trials
(:class:`Context`): the rule base, the robot's asset catalogue, the perception
:class:`~perception.predictor.Predictor` (loaded once) and the expected sequences. Each
pointing gets a fresh :class:`~perception.pipeline.Perceiver` (an empty dwell history),
each trial a fresh :class:`~intent.reasoner.Reasoner` (a new user: class priors, Eq. 2
from the prior, as ``intent demo``) and a fresh world and arm.
"""
from __future__ import annotations

import time
import zlib
from dataclasses import dataclass
from typing import Callable

from intent.harness import chain
from intent.harness.e2e import stages as S
from intent.harness.e2e.distractors import DISTRACTORS, draw_distractors
from intent.harness.e2e.rows import Row
from intent.harness.second_object import unfitting

POINT_ATTEMPTS = 3     # pointings per target before the user gives up (as intent demo)
# A user points only at what they see: a staging in which a pointed object is more than
# half hidden from the user's eye (behind the parked arm, behind another object) is drawn
# again, with the next placement seed, up to RESTAGINGS times.
POINTABLE = 0.5
RESTAGINGS = 5


@dataclass
class Setting:
    """How trials run. ``perception`` stands in for the shipped networks:
    ``(world, targets, seed, attempt, refused=()) -> chain.Perception`` (None: the real
    ones; ``refused``: the names the user refused at the earlier pointings)."""

    trials: int = 10
    seed: int = 0
    distractors: int = DISTRACTORS
    attempts: int = POINT_ATTEMPTS
    frames_per_target: int = chain.FRAMES_PER_TARGET
    weights: object = None
    threads: int = 1
    perception: Callable | None = None
    execute: bool = True


class Context:
    """What the trials of one evaluation share."""

    def __init__(self, rulebase, catalogue, setting: Setting):
        from intent.reasoner import Reasoner
        self.rulebase = rulebase
        self.catalogue = catalogue
        self.setting = setting
        self.reference = Reasoner(rulebase)        # expected sequences; never learns
        self._expected: dict[tuple, dict | None] = {}
        self._predictor = None

    def expected(self, objects, task) -> dict | None:
        key = (tuple(objects), task)
        if key not in self._expected:
            self._expected[key] = chain.expected_candidate(self.reference, objects, task)
        return self._expected[key]

    @property
    def predictor(self):
        if self._predictor is None:
            from perception.predictor import Predictor
            self._predictor = Predictor(self.setting.weights, threads=self.setting.threads)
        return self._predictor

    def perceive(self, world, targets, seed: int, attempt: int, refused=()) -> chain.Perception:
        if self.setting.perception is not None:
            return self.setting.perception(world, tuple(targets), seed, attempt,
                                           refused=tuple(refused))
        frames = chain.laser_frames(world, targets, seed=seed,
                                    frames_per_target=self.setting.frames_per_target,
                                    attempt=attempt)
        perceiver = chain.new_perceiver(self.rulebase, predictor=self.predictor,
                                        refused=refused)
        return chain.perceive(frames, perceiver)

    def new_reasoner(self, seed: int):
        from intent.habits import Eq2Learner
        from intent.reasoner import Reasoner
        return Reasoner(self.rulebase, seed=seed, learner=Eq2Learner(alpha=0.1, initial="prior"))


def trial_rng(row: Row, seed: int):
    """The trial's generator: its seed and the row (so rows draw differently)."""
    import numpy as np
    return np.random.default_rng([int(seed), zlib.crc32(row.key.encode())])


def stage_table(row: Row, seed: int, context: Context) -> dict:
    """What the trial's table holds: the second object the user will point at (rows that
    ask for one), the distractors, the liquid of a pour; drawn from ``seed``."""
    rng = trial_rng(row, seed)
    second = None
    if row.kind == "second":
        second = row.fitting[int(rng.integers(len(row.fitting)))]
    others = draw_distractors(context.rulebase, context.catalogue, row.objects, rng,
                              context.setting.distractors,
                              exclude=(second,) if second else ())
    if second is not None:
        need = chain.second_object_needed(context.rulebase,
                                          context.expected(row.objects, row.task))
        objects, task = need.pair(second), need.rule.pair_task
    else:
        need, objects, task = None, row.objects, row.task
    expected = context.expected(objects, task)
    return {"second": second, "others": others, "need": need, "expected": expected,
            "liquid": chain.liquid_for(context.rulebase, expected["steps"])}


def placement_seed(seed: int, restaging: int) -> int:
    """The seed of the trial's ``restaging``-th draw of placements (0: the trial's own);
    never another trial's seed."""
    return int(seed) + 1_000_000 * int(restaging)


def _build(row: Row, table: dict, seed: int):
    """(world, liquids, others, restagings): placements drawn until every pointed object is
    at least ``POINTABLE`` visible from the user's eye (at most ``RESTAGINGS`` times more);
    a distractor that finds no free place is left off (the trial's ``others`` lists what
    stood on the table)."""
    from robot.errors import RobotError
    pointed = row.objects + ((table["second"],) if table["second"] else ())
    for restaging in range(RESTAGINGS + 1):
        others = list(table["others"])
        while True:
            try:
                world, liquids = chain.build_world(pointed, others,
                                                   placement_seed(seed, restaging),
                                                   table["liquid"])
                break
            except RobotError as exc:
                if "no free place" not in str(exc) or not others:
                    raise
                others.pop()
        seen = chain.visible_fractions(world, pointed)
        if all(share >= POINTABLE for share in seen.values()) or restaging == RESTAGINGS:
            return world, liquids, others, restaging


def run_trial(row: Row, index: int, context: Context, say: Callable[[str], None] | None = None
              ) -> dict:
    """One trial (seed ``setting.seed + index``): the record of what happened."""
    from intent.errors import IntentError, RuleBaseError
    from perception.errors import PerceptionError
    from robot.errors import RobotError

    setting = context.setting
    seed = setting.seed + index
    started = time.perf_counter()
    record = {"trial": index, "seed": seed, "success": False, "stage": None, "reason": "",
              "others": [], "second": None, "selected": [], "pointings": 0,
              "shown": [], "restaged": 0, "proposals": 0, "accepted": None, "request": None,
              "right_part": None, "failed_step": None, "timing_s": {}}
    timing = record["timing_s"]

    def done(stage: str | None, reason: str = "") -> dict:
        record["stage"], record["reason"] = stage, reason
        record["success"] = stage is None
        timing["total_s"] = round(time.perf_counter() - started, 3)
        for k, v in timing.items():
            timing[k] = round(v, 3)
        return record

    try:
        table = stage_table(row, seed, context)
        record["second"] = table["second"]
        t = time.perf_counter()
        try:
            world, liquids, others, record["restaged"] = _build(row, table, seed)
        except RobotError as exc:
            return done(S.STAGING, str(exc))
        record["others"] = list(others)
        timing["world_s"] = time.perf_counter() - t

        def point(targets, ruled_out=()) -> tuple[chain.Perception | None, str | None]:
            try:
                seen, shown = chain.point(
                    lambda attempt, refused: context.perceive(world, targets, seed, attempt,
                                                              refused),
                    targets, setting.attempts, ruled_out)
            except PerceptionError as exc:            # the target is hidden from the user
                return None, str(exc)
            record["pointings"] += len(shown)
            record["shown"].append([list(s) for s in shown])
            return seen, None

        t = time.perf_counter()
        seen, hidden = point(row.objects)
        timing["perception_s"] = time.perf_counter() - t
        if hidden:
            return done(S.STAGING, hidden)
        record["selected"] = list(seen.selected)
        stage = S.perception_stage(row.objects, seen.selected)
        if stage:
            return done(stage, f"selected {'+'.join(seen.selected) or 'nothing'}, the user "
                               f"pointed at {'+'.join(row.objects)}")

        t = time.perf_counter()
        reasoner = context.new_reasoner(seed)
        try:
            proposals = chain.Proposals.rank(reasoner, seen.scene)
        except RuleBaseError as exc:
            return done(S.WRONG_PARTS, f"the engine could not rank the perceived scene: "
                                       f"{str(exc).splitlines()[0]}")
        yes = chain.wants(row.task, row.objects)
        while proposals.current is not None:
            proposals.answer(yes(proposals.current))
        record["proposals"] = len(proposals.answers)
        timing["reasoning_s"] = time.perf_counter() - t
        accepted = proposals.accepted
        if accepted is None:
            defaults = all(set(o.get("parts", {})) >= set(context.rulebase.default_parts(
                o["name"])) for o in seen.scene["objects"])
            return done(S.proposal_stage(False, defaults),
                        f"{row.task} not among the {len(proposals.candidates)} proposals for "
                        f"{'+'.join(row.objects)} (parts seen: " + "; ".join(
                            f"{o['name']}: {', '.join(o.get('parts', {})) or 'none'}"
                            for o in seen.scene["objects"]) + ")")
        record["accepted"] = {"rule": accepted["rule"], "task": accepted["task"],
                              "objects": accepted["objects"]}

        final = accepted
        need = chain.second_object_needed(context.rulebase, accepted)
        if need is not None:
            record["request"] = need.request()
            if say is not None:
                say(f"robot: {need.request()}")
            second = table["second"]
            if second is None:     # a row file's single row whose table has nothing fitting
                return done(S.STAGING, f"{need.request()} — nothing on the table fits")
            t = time.perf_counter()
            seen2, hidden = point((second,), unfitting(context.rulebase, need,
                                                       context.catalogue))
            timing["perception_s"] += time.perf_counter() - t
            if hidden:
                return done(S.STAGING, hidden)
            record["selected"].append(list(seen2.selected))
            stage = S.perception_stage((second,), seen2.selected)
            if stage:
                return done(stage, f"second pointing: selected "
                                   f"{'+'.join(seen2.selected) or 'nothing'}, the user pointed "
                                   f"at {second}")
            _, final = chain.complete(reasoner, need, seen.scene["objects"][0],
                                      seen2.scene["objects"][0])
            if final is None:
                return done(S.WRONG_PARTS, f"no {need.rule.pair_task} candidate for "
                                           f"{'+'.join(need.pair(second))} with the parts seen")
            record["accepted"]["completed"] = {"rule": final["rule"], "task": final["task"],
                                               "objects": final["objects"]}

        stage = S.sequence_stage(final["steps"], table["expected"]["steps"])
        record["right_part"] = stage is None
        if stage:
            return done(stage, "the sequence of the parts seen differs from the rule base's: "
                               + _steps_text(final["steps"]) + " instead of "
                               + _steps_text(table["expected"]["steps"]))
        if not setting.execute:
            return done(None)

        from robot.executor import Executor
        executor = Executor(world, seed=seed, liquids=liquids)
        results, timing["execution_s"] = chain.execute(executor, final["steps"])
        record["execution"] = [{"action": r["action"], "success": r["success"],
                                "reason": r["reason"]} for r in results]
        stage, index_failed = S.execution_stage(results)
        if stage:
            record["failed_step"] = index_failed
            return done(stage, f"step {index_failed}: {results[index_failed - 1]['reason']}")
        return done(None)
    except (IntentError, PerceptionError, RobotError) as exc:
        return done(S.ERROR, f"{type(exc).__name__}: {exc}")


def _steps_text(steps) -> str:
    from intent.harness.demo.summary import step_label
    return ", ".join(step_label(s) for s in steps)


__all__ = ["Setting", "Context", "run_trial", "stage_table", "trial_rng", "POINT_ATTEMPTS"]
