"""Success rates and motion of the primitives and of whole tasks over seeded placements.

Trial ``i`` of a primitive or a task row builds a fresh world with seed ``seed + i`` (the
objects placed at random on the table), runs the action sequence through
:class:`robot.executor.Executor` and counts its success check.

* **Primitives.** grasp, push and press are tried on the ``(object, part)`` pairs whose
  part affords the action — the caller passes those atoms (the harness takes them from the
  rule base's OA relations); placeOn and the tool-use actions on the set-ups of
  ``robot/assets/eval_trials.json`` (read by :mod:`robot.eval_config`). Trials cycle
  through the pairs; per-pair counts are kept. A trial that needs the object in the hand
  first (placeOn, tool use) and whose set-up grasp fails is counted under
  ``setup_failures``, not as a trial of the primitive. A pair on an object the world
  cannot move (the work table, placement ``fixed``) is not tried and is listed under
  ``not_tried`` with the reason.
* **Task rows** ``(objects, task, steps, liquid)`` run the sequence the caller gives in a
  world holding the liquid it gives (the harness takes both from the rule base: the fusion
  rules, so robot-eval executes what the reasoning proposes, and ``logic/staging.pl``). A
  row the arm cannot carry out by itself is listed under ``skipped_tasks`` with the reason:
  no sequence, an action without a primitive, a sequence that needs an object already in
  the hand or a second object (the end-to-end chain asks the user to point at one and runs
  the pair), or what the caller says cannot run (the harness: a step that must move the
  fixed table, by ``logic/staging.pl``'s ``moves/1``).

Every trial's motion is measured (:mod:`robot.motion_meter`): simulated seconds from the
start to the end of the sequence, peak joint speed and jerk, contacts of the arm and hand
with anything the sequence does not name. The real-time factor is simulated time over the
wall-clock time of everything the controller did (planning, IK, physics), world building
excluded.
"""
from __future__ import annotations

import time
from collections import Counter
from typing import Callable

import numpy as np

from robot import actions as A
from robot import eval_config as CFG
from robot import executor as E
from robot import liquid as L
from robot import world as W
from robot.errors import RobotError



def _world(objects, seed, liquid=None):
    """(world, liquids): with ``liquid={container: drops}`` the drops are built in
    (:mod:`robot.liquid`), else a plain world and no liquids."""
    objects = tuple(dict.fromkeys(objects))
    if liquid:
        return L.build_world(objects, liquid=liquid, seed=seed, arm=True)
    return W.build_world(objects=objects, seed=seed, arm=True), {}


class _Tally:
    def __init__(self):
        self.trials = 0
        self.successes = 0
        self.setup_failures = 0
        self.by_target: dict[str, dict] = {}
        self.failures: list[str] = []
        self.seconds: list[float] = []
        self.peak_speed = 0.0
        self.peak_jerk = 0.0
        self.contacts: Counter = Counter()
        self.trials_touching = 0

    def add(self, key: str, success: bool, reason: str, motion: dict) -> None:
        self.trials += 1
        self.successes += bool(success)
        entry = self.by_target.setdefault(key, {"trials": 0, "successes": 0})
        entry["trials"] += 1
        entry["successes"] += bool(success)
        if not success:
            self.failures.append(reason)
        self.seconds.append(motion["sim_seconds"])
        self.peak_speed = max(self.peak_speed, motion["peak_joint_speed"])
        self.peak_jerk = max(self.peak_jerk, motion["peak_joint_jerk"])
        self.contacts.update(motion["off_target_contacts"])
        self.trials_touching += bool(motion["off_target_contacts"])

    def as_dict(self, keep_failures: int = 5) -> dict:
        out = {"trials": self.trials, "successes": self.successes,
               "rate": self.successes / self.trials if self.trials else None,
               "by_target": self.by_target, "failures": self.failures[:keep_failures],
               "motion": {
                   "median_sim_seconds": float(np.median(self.seconds)) if self.seconds
                   else None,
                   "peak_joint_speed": self.peak_speed,
                   "peak_joint_jerk": self.peak_jerk,
                   "off_target_contacts": dict(self.contacts),
                   "trials_with_off_target_contacts": self.trials_touching}}
        if self.setup_failures:
            out["setup_failures"] = self.setup_failures
        return out


class Evaluation:
    """Accumulates trials and the simulation/wall time they took."""

    def __init__(self, seed: int = 0, progress: Callable[[str], None] | None = None):
        self.seed = seed
        self.sim_time = 0.0
        self.wall_time = 0.0
        self.progress = progress or (lambda _label: None)

    def _execute(self, objects, steps, seed, liquid=None):
        world, liquids = _world(objects, seed, liquid)
        executor = E.Executor(world, seed=seed, liquids=liquids)
        results = executor.run(steps)
        self.sim_time += executor.arm.sim_time
        self.wall_time += executor.wall_time
        return results, executor.motion

    # --- primitives ------------------------------------------------------------------------
    def primitive(self, name: str, trials: int, pairs=()) -> dict:
        """One primitive over ``trials`` trials; grasp, push and press on ``pairs``
        (``(object, part)``, from the caller), the others on the set-ups of
        :func:`robot.eval_config.trials`."""
        tally = _Tally()
        setups = CFG.trials()
        table = setups.tool_use[name] if name in setups.tool_use else \
            setups.place_on if name == "placeOn" else tuple(pairs)
        if not table:
            out = tally.as_dict()
            out["not_run"] = f"no (object, part) affords {name}"
            return out
        for i in range(trials):
            seed = self.seed + i
            entry = table[i % len(table)]
            if name in setups.tool_use:
                # Tool use: grasp the tool by the set-ups' grasp part, then act.
                tool, part, target, liquid = entry
                objects = (tool,) + ((target[0],) if target else ())
                steps = [("grasp", tool, setups.tool_grasp_part, None), (name, tool, part, target)]
                (grasp, act), motion = self._execute(objects, steps, seed, liquid=liquid)
                key = (f"{tool}/{part}" if part else tool) + \
                    f"->{target[0] if target else E.DEFAULT_PLACE}"
            elif name == "placeOn":
                obj, part, dest, dest_part = entry
                objects = (obj,) if dest == E.DEFAULT_PLACE else (obj, dest)
                steps = [("grasp", obj, part, None), ("placeOn", obj, None, (dest, dest_part))]
                (grasp, act), motion = self._execute(objects, steps, seed)
                key = f"{obj}->{dest}" + (f"/{dest_part}" if dest_part else "")
            else:
                obj, part = entry
                (act,), motion = self._execute((obj,), [(name, obj, part, None)], seed)
                grasp, key = None, f"{obj}/{part}"
            if grasp is not None and not grasp["success"]:
                tally.setup_failures += 1
                tally.failures.append(grasp["reason"])
            else:
                tally.add(key, act["success"], act["reason"], motion)
            self.progress(f"{name} {i + 1}/{trials}")
        return tally.as_dict()

    # --- tasks -----------------------------------------------------------------------------
    def tasks(self, trials: int, rows) -> tuple[dict, dict]:
        """({task key: tally}, {task key: why it was not run}) for task rows
        ``[(objects, task, steps | None, liquid)]`` (SPEC §8 step dicts, None: the rule base
        gives the row no sequence; ``liquid``: ``{container: drops}`` the world holds)."""
        done, skipped = {}, {}
        for objects, task, steps, liquid in rows:
            key = f"{'+'.join(objects)}:{task}"
            why = why_not(objects, steps)
            if why:
                skipped[key] = why
                continue
            parsed = E.parse_steps(steps)
            tally = _Tally()
            for i in range(trials):
                results, motion = self._execute(objects, parsed, self.seed + i, liquid=liquid)
                ok = all(r["success"] for r in results)
                reason = next((r["reason"] for r in results if not r["success"]), "")
                tally.add(key, ok, reason, motion)
                self.progress(f"{key} {i + 1}/{trials}")
            d = tally.as_dict()
            d.pop("by_target")
            d["steps"] = steps
            done[key] = d
        return done, skipped

    @property
    def realtime_factor(self) -> float:
        return self.sim_time / self.wall_time if self.wall_time > 0 else float("nan")


def why_not(objects, steps) -> str | None:
    """Why a task row cannot be run by the arm alone, or None when it can."""
    if steps is None:
        return "the rule base has no fusion rule for it"
    parsed = E.parse_steps(steps)
    missing = sorted({action for action, _, _, _ in parsed} - set(A.EXECUTABLE))
    if missing:
        return f"needs {', '.join(missing)} (not implemented)"
    if _places_before_grasping(parsed):
        return ("the sequence places onto a part without grasping anything first: it needs "
                "an object in the hand, a second object the user points at")
    return _not_alone(parsed)


def _places_before_grasping(parsed) -> bool:
    for action, _, _, _ in parsed:
        if action == "grasp":
            return False
        if action == "placeOn":
            return True
    return False


def _not_alone(parsed) -> str | None:
    """Why the arm cannot do a tool-use sequence (parsed steps) by itself, or None: a pour
    or an insertion with nothing to receive it, or a tool step with an object that was never
    grasped (the single mug's pourIn: the mug receives, the source is someone else's)."""
    grasped = set()
    for action, obj, _, target in parsed:
        if action == "grasp":
            grasped.add(obj)
        elif action in A.TOOL_USE:
            if obj not in grasped:
                return (f"{action} acts with {obj} without grasping it: the arm alone has "
                        f"nothing to do it with (needs a second object the user points at)")
            if action in A.NEEDS_TARGET and target is None:
                return (f"{action} with {obj} names no receiving container: the arm alone "
                        f"cannot do it (needs a second object the user points at)")
    return None


def trial_count(trials: int, primitives, rows) -> int:
    """How many trials :func:`run` makes (for a progress bar)."""
    runnable = sum(1 for objects, _, steps, _ in rows if why_not(objects, steps) is None)
    return trials * (len(primitives) + runnable)


def run(trials: int = 8, seed: int = 0, primitives=A.MEASURED, atoms=(),
        task_rows=(), skipped_tasks=None, progress=None) -> dict:
    """The ``robot-eval`` report (SPEC §8 shape plus details).

    ``atoms``: ``[(object, part, action)]`` the rule base affords (grasp, push and press are
    tried on the pairs with that action); ``task_rows``: ``[(objects, task, steps | None,
    liquid)]``, the whole tasks with the sequences the caller's reasoning gives them and the
    liquid their worlds hold; ``skipped_tasks``: ``{task key: why}`` the caller already knows
    cannot run (reported with the rows this module finds it cannot run).
    """
    ev = Evaluation(seed=seed, progress=progress)
    start = time.perf_counter()
    catalogue = W.available_objects()
    pairs: dict[str, list] = {}
    not_tried = {}
    for obj, part, action in atoms:
        if obj in catalogue and catalogue[obj].placement == "fixed":
            not_tried[f"{action} {part}({obj})"] = (f"{obj} is fixed in the world (the work "
                                                    f"table): nothing can move it")
            continue
        pairs.setdefault(action, []).append((obj, part))
    report = {"primitives": {name: ev.primitive(name, trials, pairs.get(name, ()))
                             for name in primitives}}
    report["not_tried"] = not_tried
    report["tasks"], skipped = ev.tasks(trials, task_rows)
    report["skipped_tasks"] = {**(skipped_tasks or {}), **skipped}
    report["realtime_factor"] = ev.realtime_factor
    report["sim_seconds"] = ev.sim_time
    report["wall_seconds"] = time.perf_counter() - start
    report["trials"] = trials
    report["seed"] = seed
    return report
