"""``run_demo``: one pass of the chain on a scenario, with the summary and pictures.

1. **world** — the work table with the Jaco and the scenario's objects (pointed ones first),
   liquid in the container a pour would empty;
2. **laser** — the seated user dwells the laser on one object, or on two one after the
   other; when the robot's display shows other objects than the ones pointed at (or none),
   the user refuses them and points again, up to ``attempts`` times, with a new wobble of
   the hand, and perception rules the refused names out (:func:`intent.harness.chain.point`);
3. **perception** — the shipped networks turn the frames into the SPEC §8 scene. Nothing
   is read from the simulator's labels here;
4. **proposals** — the fused ranking (OT + OA + D-S) of that scene;
5. **confirmation** — a simulated user answers y/n per proposal, accepting the one of the
   task it wants for the objects it pointed at (or a person at the terminal does,
   ``interactive``, through :mod:`intent.session`); the yes teaches the habit learner;
   a yes to a single-object task whose sequence needs a second object (a single mug's
   pourIn: from what?, ``logic/second_object.pl``) makes the robot say what it needs, the
   user points at a fitting object on the table, and the pair task's sequence goes on;
6. **execution** — the accepted sequence runs step by step on the simulated Jaco, every
   step with its success check read from the simulation;
7. **record** — frames, an image strip, a short GIF of the arm, and ``summary.json``.

``success`` is true only when every link held: perception selected exactly the objects the
user pointed at, in order; a proposal was accepted (for the simulated user: the one of its
intended task); and every executed step passed its check. A wrong object, a refused list
or a failed primitive leaves ``success`` false and ``failure`` says where the chain broke.
"""
from __future__ import annotations

import json
import sys
import time
from pathlib import Path

from intent.errors import IntentError, RuleBaseError
from intent.harness import chain
from intent.harness.demo.media import Camera, Recorder, bystander_view, write_images
from intent.harness.demo.scenario import (DemoConfig, Scenario, check_scenario, scenario_of,
                                          stage)
from intent.harness.second_object import unfitting


def render_and_perceive(world, scenario: Scenario, config: DemoConfig, rulebase,
                        attempt: int = 0, refused=()) -> chain.Perception:
    """The default perception stage: the user's laser frames through the shipped networks,
    the names the user ``refused`` ruled out."""
    frames = chain.laser_frames(world, scenario.attend, seed=scenario.seed,
                                frames_per_target=config.frames_per_target, attempt=attempt)
    perceiver = chain.new_perceiver(rulebase, config.weights, threads=config.threads,
                                    refused=refused)
    return chain.perceive(frames, perceiver)


def propose_and_confirm(reasoner, perceived: dict, scenario: Scenario,
                        config: DemoConfig) -> tuple[chain.Proposals | None, str | None]:
    """(the proposals with the user's answers, the failure or None)."""
    if not perceived["objects"]:
        return None, "perception selected no object"
    try:
        proposals = chain.Proposals.rank(reasoner, perceived)
    except RuleBaseError as exc:
        # The engine could not evaluate what perception saw (e.g. an object none of whose
        # parts was detected): the run fails and says where.
        return None, ("reasoning failed on the perceived scene: "
                      f"{str(exc).splitlines()[0]}")
    if config.interactive:
        _ask_a_person(proposals, config)
    else:
        yes = chain.wants(scenario.intent, scenario.attend)
        while proposals.current is not None:
            proposals.answer(yes(proposals.current))
    return proposals, None if proposals.accepted is not None else "no proposal was accepted"


def _ask_a_person(proposals: chain.Proposals, config: DemoConfig) -> None:
    """One round of :func:`intent.session.run_session` with a person's y/n answers."""
    from intent.session import run_session

    result = run_session(proposals.reasoner, proposals.scene, config.answers or sys.stdin,
                         config.say, rounds=1)
    if not result.rounds:
        return
    round_ = result.rounds[0]
    proposals.answers = [{"rank": c["rank"], "task": c["task"], "rule": c["rule"],
                          "answer": "n"} for c in proposals.candidates[:round_.proposals]]
    if round_.accepted is not None and proposals.answers:
        proposals.answers[-1]["answer"] = "y"
        proposals.accepted, proposals.learned = round_.accepted, round_.learned


def ask_for_second_object(world, scenario: Scenario, config: DemoConfig, reasoner, proposals,
                          seen: chain.Perception, perception):
    """(what happened, the candidate to execute, the failure or None) after the yes.

    When the accepted single-object task needs a second object, the robot says so in one
    sentence, the user points at a fitting object on the table (the scenario's ``second``,
    else the first fitting one of the others), and the chain goes on with the pair task's
    candidate for the completed pair. Otherwise nothing happens: (None, accepted, None).
    """
    from dataclasses import replace
    accepted = proposals.accepted
    need = chain.second_object_needed(reasoner.rulebase, accepted)
    if need is None:
        return None, accepted, None
    if config.interactive:
        config.say(f"robot: {need.request()}")
    target = scenario.second or next(
        (o for o in scenario.others if need.fits(reasoner.rulebase, o)), None)
    record = {"request": need.request(), "need": need.as_dict(), "pointed_at": target,
              "attempts": [], "single": accepted, "perception": None}
    if target is None:
        return record, None, f"{need.request()} — nothing on the table fits"
    pointed = replace(scenario, attend=(target,))
    from robot.world import available_objects
    second, shown = chain.point(
        lambda attempt, refused: perception(world, pointed, attempt, refused=refused),
        (target,), config.attempts, unfitting(reasoner.rulebase, need, available_objects()))
    record["attempts"] = [list(s) for s in shown]
    record["perception"] = second
    if second.selected != (target,):
        return record, None, (f"perception selected {'+'.join(second.selected) or 'nothing'} "
                              f"at the second pointing, the user pointed at {target}")
    scene, candidate = chain.complete(reasoner, need, seen.scene["objects"][0],
                                      second.scene["objects"][0])
    record["scene"] = scene
    if candidate is None:
        return record, None, (f"no {need.rule.pair_task} proposal for "
                              f"{'+'.join(need.pair(target))} with the parts perceived")
    return record, candidate, None


def _joined(first: chain.Perception, second: chain.Perception) -> chain.Perception:
    """Both pointings as one record of frames (the second's indices after the first's)."""
    offset = len(first.frames)
    log = first.log + [dict(e, frame=e["frame"] + offset) for e in second.log]
    selected = dict(first.selection_frames)
    selected.update({o: k + offset for o, k in second.selection_frames.items()})
    return chain.Perception(first.scene, first.frames + second.frames, log, selected,
                            first.seconds + second.seconds)


def run_demo(config: DemoConfig | None = None) -> dict:
    """Run the demo; returns the summary (SPEC §8's keys first, then the details)."""
    from intent.habits import Eq2Learner
    from intent.reasoner import Reasoner
    from robot.executor import Executor

    config = config or DemoConfig()
    if config.frames_per_target < 1:
        raise IntentError(f"--frames {config.frames_per_target}: must be at least 1")
    if config.attempts < 1:
        raise IntentError(f"--attempts {config.attempts}: must be at least 1")
    started = time.perf_counter()
    # A new user (no profile) learns in memory with Eq. 2 from the class prior; a profile
    # brings its own learner and keeps what this run's yes teaches.
    reasoner = Reasoner(config.logic, profile=config.profile, seed=0,
                        learner=None if config.profile is not None
                        else Eq2Learner(alpha=0.1, initial="prior"))
    rulebase = reasoner.rulebase
    scenario = scenario_of(config)
    check_scenario(scenario, rulebase)
    wanted = reasoner.scene({"objects": [{"name": o} for o in scenario.attend]})
    tasks = reasoner.priors(wanted)
    if not config.interactive and scenario.intent not in tasks:
        raise IntentError(f"--intent {scenario.intent}: not a task of "
                          f"{'+'.join(scenario.attend)} (have {', '.join(tasks) or 'none'})")
    scenario = stage(scenario, config, reasoner)
    perception = config.perception or (
        lambda world, scenario, attempt, refused=(): render_and_perceive(
            world, scenario, config, rulebase, attempt, refused))
    timing = {}

    t = time.perf_counter()
    world, liquids = chain.build_world(scenario.attend, scenario.others, scenario.seed,
                                       dict(scenario.liquid))
    timing["world_s"] = time.perf_counter() - t

    t = time.perf_counter()
    seen, shown = chain.point(
        lambda attempt, refused: perception(world, scenario, attempt, refused=refused),
        scenario.attend, config.attempts)
    attempts = [list(s) for s in shown]    # what the robot showed after each pointing
    timing["perception_s"] = time.perf_counter() - t
    detected = seen.selected
    perception_ok = detected == scenario.attend

    t = time.perf_counter()
    proposals, failure = propose_and_confirm(reasoner, seen.scene, scenario, config)
    accepted = proposals.accepted if proposals is not None else None
    if not perception_ok and detected:
        # The wrong objects: whatever happened next, this is where the chain broke.
        failure = (f"perception selected {'+'.join(detected)}, the user pointed at "
                   f"{'+'.join(scenario.attend)}")
    second = None
    if accepted is not None and failure is None:
        second, accepted, failure = ask_for_second_object(world, scenario, config, reasoner,
                                                          proposals, seen, perception)
        if second is not None and second["perception"] is not None:
            seen = _joined(seen, second.pop("perception"))
        elif second is not None:
            second.pop("perception")
    timing["reasoning_s"] = time.perf_counter() - t

    out = Path(config.out) if config.out is not None else None
    view = bystander_view(world, scenario.attend + ((second["pointed_at"],) if second and
                                                    second["pointed_at"] else ()))
    recorder = Recorder(world, view) if (config.video and out is not None
                                           and accepted is not None) else None
    snapshot = Camera(world, view) if out is not None else None
    execution, step_images, timing["execution_s"] = [], [], 0.0
    try:
        before = snapshot() if snapshot is not None else None
        if accepted is not None:
            executor = Executor(world, seed=scenario.seed, liquids=liquids)
            if recorder is not None:
                executor.arm.step_hooks.append(recorder)
            on_step = (lambda i, step, result: step_images.append(snapshot())) \
                if snapshot is not None else None
            execution, timing["execution_s"] = chain.execute(executor, accepted["steps"],
                                                             on_step)
    finally:
        for renderer in (recorder, snapshot):
            if renderer is not None:
                renderer.close()
    bad = next((r for r in execution if not r["success"]), None)
    if bad is not None and failure is None:
        failure = f"{bad['action']} failed: {bad['reason']}"
    timing["total_s"] = time.perf_counter() - started

    success = (failure is None and perception_ok and accepted is not None
               and bool(execution) and all(r["success"] for r in execution))
    summary = {
        "success": success,
        "scene": proposals.scene.to_dict() if proposals is not None else seen.scene,
        "candidates": proposals.candidates if proposals is not None else [],
        "accepted": accepted,
        "execution": execution,
        "images": [],
        # --- details, beyond SPEC §8 -----------------------------------------------------
        "failure": failure,
        "user": {"kind": "person" if config.interactive else "simulated",
                 "pointed_at": list(scenario.attend),
                 "intent": None if config.interactive else scenario.intent,
                 "answers": proposals.answers if proposals is not None else [],
                 "proposals": len(proposals.answers) if proposals is not None else 0,
                 "learned": proposals.learned if proposals is not None else None},
        "perception": {"ok": perception_ok, "detected": list(detected), "attempts": attempts,
                       "frames": len(seen.frames), "fps": round(seen.fps, 1),
                       "log": seen.log},
        "second_object": second,
        "unsure": proposals.unsure if proposals is not None else None,
        "world": {"objects": list(world.objects), "seed": scenario.seed,
                  "liquid": dict(scenario.liquid)},
        "timing_s": {k: round(v, 3) for k, v in timing.items()},
    }
    if out is not None:
        summary["images"] = [str(p) for p in write_images(
            summary, seen, before, step_images, recorder, out)]
        (out / "summary.json").write_text(json.dumps(summary, indent=1) + "\n")
    return summary
