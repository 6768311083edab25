"""The demo-like evaluation: perception on scenes staged as the demo stages them.

For every row (:func:`perception.staging.scenario_rows`: each object alone, then the
two-object rows) and each of ``trials`` trials, a staging (:func:`perception.staging.
staged_world`: two distractors, look-alikes included) is built as the demo builds it, the
user's laser dwells on the row's objects in order (:func:`perception.synth.laser_frames`,
the demo's own frames: the world's camera, colours and light, ``frames_per_target`` frames
per object) and the frames go through :class:`perception.pipeline.Perceiver`. Figures:

* ``selection_accuracy`` — the share of trials whose scene lists exactly the row's objects
  in the row's order (what the demo requires to go on);
* ``position_accuracy`` — per attention position k, the share of trials whose k-th selected
  object is the row's k-th (per row; per object over every row that points at it, by
  position, in ``per_object``);
* ``parts_exact`` — over the pointed objects selected at their right position: the share
  whose reported parts are exactly the object's functional parts that are visible (at least
  ``min_part_px`` true pixels of a frame ``REFERENCE_HEIGHT`` high) and that the ontology
  gives it (``allowed_parts``): the robot grasps and uses the part the scene reports. The
  perceiver scores what it saw: it lists no part it did not see (``unseen_parts=None``;
  the product's scenes add them at a prior confidence, :class:`perception.pipeline.
  Perceiver`);
* ``failures`` — per row, what the scene said instead: ``X→Y`` (X pointed, Y selected in
  its place; ``none``: nothing), ``X parts P`` (X right, its parts P not the visible ones),
  ``hidden`` (a pointed object out of the camera's view: no perceiver could see it);
* ``fps`` — frames / the wall time of ``Perceiver.observe`` and ``scene()``.

The trial seeds (:func:`perception.seeds.staged_evaluation_seed`) lie in the evaluation
range; a trial's seed fixes its distractors, the world's placements and the wobble, as
``intent demo --seed`` does.
"""
from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np

from perception.errors import PerceptionError
from perception.seeds import staged_evaluation_seed
from perception.staging import Row, Staging, scenario_rows, staged_world


@dataclass
class Trial:
    """What perception made of one staged trial."""

    staging: Staging
    hidden: bool = False                 # a pointed object was out of view
    scene: dict = field(default_factory=lambda: {"objects": []})
    expected_parts: list = field(default_factory=list)   # per pointed object: visible parts
    frames: int = 0
    seconds: float = 0.0

    @property
    def selected(self) -> list[str]:
        return [o["name"] for o in self.scene["objects"]]


def run_trial(predictor, staging: Staging, world, synth=None, allowed_parts=None,
              frames_per_target: int = 8, min_part_px: int = 4, perceiver_kwargs=None) -> Trial:
    """The demo's perception of one staged world: its laser frames through a Perceiver."""
    from perception.pipeline import Perceiver
    from perception.synth import SceneRenderer, SynthConfig, laser_frames
    from robot.world import available_objects

    synth = synth or SynthConfig()
    labels = predictor.labels
    pointed = list(staging.row.objects)
    try:
        frames = laser_frames(world, pointed, seed=staging.seed,
                              frames_per_target=frames_per_target, labels=labels, config=synth)
    except PerceptionError:          # a pointed object out of the camera's view
        return Trial(staging, hidden=True)
    with SceneRenderer(world, labels, synth) as renderer:
        _, truth_obj, truth_part = renderer.render_as_built()
    catalogue = available_objects()
    expected = [visible_parts(name, truth_obj, truth_part, labels, catalogue[name].parts,
                              allowed_parts, synth.scaled_px(min_part_px)) for name in pointed]
    perceiver = Perceiver(predictor, allowed_parts=allowed_parts,
                          **{"unseen_parts": None, **(perceiver_kwargs or {})})
    t0 = time.perf_counter()
    for frame in frames:
        perceiver.observe(frame)
    scene = perceiver.scene()
    return Trial(staging, False, scene, expected, len(frames), time.perf_counter() - t0)


def visible_parts(name, truth_obj, truth_part, labels, asset_parts, allowed_parts,
                  min_px) -> set:
    """The functional parts of object ``name`` with at least ``min_px`` true pixels in view,
    restricted to the ontology's parts of it when ``allowed_parts`` is given."""
    mask = truth_obj == labels.object_index(name)
    counts = np.bincount(truth_part[mask], minlength=len(labels.parts) + 1)
    seen = {labels.part_name(p) for p in range(1, len(counts)) if counts[p] >= min_px}
    seen &= set(asset_parts)
    if allowed_parts is not None:
        seen &= set(allowed_parts(name))
    return seen


class RowScore:
    """The figures of one row, trial by trial (module docstring)."""

    def __init__(self, row: Row):
        self.row = row
        self.trials = self.correct = self.parts_exact = self.parts_checked = 0
        self.position_correct = [0] * len(row.objects)
        self.failures: dict[str, int] = {}
        self.detail: list[dict] = []

    def add(self, trial: Trial, per_object: dict) -> None:
        self.trials += 1
        self.detail.append({"seed": trial.staging.seed,
                            "distractors": list(trial.staging.distractors),
                            "hidden": trial.hidden, "scene": trial.scene["objects"]})
        if trial.hidden:
            self._fail("hidden")
            for k, name in enumerate(self.row.objects):
                _tally(per_object, name, k, False)
            return
        selected = trial.selected
        self.correct += selected == list(self.row.objects)
        for k, name in enumerate(self.row.objects):
            got = selected[k] if k < len(selected) else None
            ok = got == name
            self.position_correct[k] += ok
            _tally(per_object, name, k, ok)
            if not ok:
                self._fail(f"{name}→{got or 'none'}")
                continue
            reported = set(trial.scene["objects"][k].get("parts", ()))   # none seen
            self.parts_checked += 1
            if reported == trial.expected_parts[k]:
                self.parts_exact += 1
            else:
                self._fail(f"{name} parts {'+'.join(sorted(reported)) or 'none'}")

    def _fail(self, key: str) -> None:
        self.failures[key] = self.failures.get(key, 0) + 1

    def to_dict(self) -> dict:
        n = self.trials
        return {"row": self.row.key, "objects": list(self.row.objects), "trials": n,
                "correct": self.correct,
                "selection_accuracy": self.correct / n if n else 0.0,
                "position_accuracy": [c / n if n else 0.0 for c in self.position_correct],
                "parts_exact": self.parts_exact, "parts_checked": self.parts_checked,
                "failures": dict(sorted(self.failures.items())), "detail": self.detail}


def evaluate_staged(predictor, trials: int, seed: int, rows: list[Row] | None = None,
                    allowed_parts=None, synth=None, frames_per_target: int = 8,
                    min_part_px: int = 4, progress=None, perceiver_kwargs=None) -> dict:
    """Run the protocol of the module docstring; return the figures (JSON-ready)."""
    from perception.synth import SynthConfig

    synth = synth or SynthConfig()
    rows = scenario_rows() if rows is None else rows
    scores, per_object = [], {}
    frames_done, busy, done = 0, 0.0, 0
    for row in rows:
        score = RowScore(row)
        for t in range(trials):
            staging, world = staged_world(row, staged_evaluation_seed(seed, row.key, t))
            trial = run_trial(predictor, staging, world, synth, allowed_parts,
                              frames_per_target, min_part_px, perceiver_kwargs)
            score.add(trial, per_object)
            frames_done += trial.frames
            busy += trial.seconds
            done += 1
            if progress is not None:
                progress(done, len(rows) * trials)
        scores.append(score)
    total = sum(s.trials for s in scores)
    checked = sum(s.parts_checked for s in scores)
    return {
        "trials_per_row": trials,
        "rows": [s.to_dict() for s in scores],
        "selection_accuracy": sum(s.correct for s in scores) / total if total else 0.0,
        "parts_exact": sum(s.parts_exact for s in scores) / checked if checked else 0.0,
        "per_object": {name: _object_figures(v) for name, v in sorted(per_object.items())},
        "fps": frames_done / busy if busy > 0 else 0.0,
        "frames": frames_done,
        "seed": seed,
        "frame_size": [synth.height, synth.width],
    }


def _tally(per_object: dict, name: str, position: int, ok: bool) -> None:
    """Count one pointing at ``name`` as the ``position``-th object (0-based)."""
    entry = per_object.setdefault(name, {})
    n, k = entry.get(position, (0, 0))
    entry[position] = (n + 1, k + bool(ok))


def _object_figures(counts: dict) -> dict:
    """``{"pointed", "correct", "accuracy", "by_position": {"1": {"pointed", "accuracy"}, …}}``
    of one object's ``{position: (pointed, correct)}``."""
    n = sum(v[0] for v in counts.values())
    k = sum(v[1] for v in counts.values())
    return {"pointed": n, "correct": k, "accuracy": round(k / n, 4) if n else 0.0,
            "by_position": {str(p + 1): {"pointed": v[0], "accuracy": round(v[1] / v[0], 4)}
                            for p, v in sorted(counts.items())}}
