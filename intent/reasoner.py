"""The Python harness researchers script against (SPEC §8): rank, feedback, export.

::

    from intent import Reasoner
    r = Reasoner(profile="me.json")                 # stock rule base, one user's habits
    scene = {"objects": [{"name": "knife", "confidence": 0.97}]}
    best = r.rank(scene)[0]                         # SPEC §8 candidate dict
    r.feedback(scene, best)                         # the user said yes: learn and save
    r.export(scene)                                 # the ProbLog program, habits included

One :class:`~intent.engine.Engine` per Reasoner prepares the rule database once.  Each scene
*structure* (its objects in attention order and the parts detected on them) is compiled
once and kept here together with its fusion-rule instances and its class priors, so a habit
update or a new detection confidence re-ranks by re-weighting only (SPEC §11), never by
re-grounding.
"""
from __future__ import annotations

import functools
import random
import threading
from collections import OrderedDict
from dataclasses import dataclass
from pathlib import Path
from typing import Mapping

from intent.errors import IntentError, SceneError
from intent.reasoning import fused as fused_reasoning

MODES = ("fused", "task", "action")


def _serialised(method):
    """Run ``method`` under the Reasoner's lock: the engine's ProbLog database, the scene
    cache, the tie-breaking RNG and the learner are shared state, and ProbLog's engine is
    not reentrant across threads (two threads grounding at once fail with "Stack not empty
    at end of execution!"; two feedbacks at once lose one). The lock is reentrant, so a
    serialised method may call another."""
    @functools.wraps(method)
    def locked(self, *args, **kwargs):
        with self._lock:
            return method(self, *args, **kwargs)
    return locked


@dataclass
class _Prepared:
    """What the Reasoner keeps per scene structure."""

    compiled: object          # the engine's compiled scene
    instances: list           # fusion-rule instances of the focus group
    priors: object            # marginals without habits (the class priors), for feedback
    group_priors: dict        # {task: p} of the focus group's tasks in ``priors``


class Reasoner:
    """Rank candidates for a scene, learn from the user's yes, export the program.

    ``logic``: a rule base directory (None: the stock one) or a loaded ``RuleBase``.  ``profile``: a path (opened,
    created if missing) or an :class:`intent.profile.Profile`, or None for no persistence
    (habits are then learned in memory only).  ``seed`` seeds the RNG that breaks exact ties
    uniformly at random (SPEC §6.2).  ``policy`` is the :class:`EvidencePolicy` turning
    probabilities into intervals, or its mode name (``"point"``: the paper's fixed-interval
    fusion, ``"reliability"``, ``"yielding"``, ``"shared"``, ``"frequencies"``: the default);
    ``unsure_mu`` the μ threshold below which the best candidate is "unsure"; ``mp_form`` the
    modus-ponens form (one of ``intent.ds.MODUS_PONENS_FORMS``, default the material
    implication without renormalisation).  ``learner`` replaces the profile's
    learner (or the default learner of :mod:`intent.habits` when there is no profile).

    One Reasoner may be shared by several threads (e.g. ROS callbacks): every method that
    touches the engine, the cache or the learner runs under one lock (:func:`_serialised`),
    so concurrent calls are serialised, each whole.
    """

    def __init__(self, logic=None, profile=None, *, seed: int = 0,
                 policy: fused_reasoning.EvidencePolicy | str | None = None,
                 unsure_mu: float = fused_reasoning.UNSURE_MU,
                 mp_form: str = "material", learner=None):
        from intent.engine import Engine
        from intent.rulebase import RuleBase

        self._lock = threading.RLock()
        self.rulebase = logic if isinstance(logic, RuleBase) else RuleBase.load(logic)
        self.engine = Engine(self.rulebase)
        self.policy = fused_reasoning.EvidencePolicy.named(policy)
        self.unsure_mu = float(unsure_mu)
        self.mp_form = mp_form
        self.rng = random.Random(seed)
        self.profile = self._open_profile(profile, learner)
        # Without a profile the learner lives here; with one it is the profile's (which may
        # replace it when it re-reads the file under its lock), see the ``learner`` property.
        self._learner = None if self.profile is not None else (
            learner if learner is not None else _default_learner())
        self._preferences = None if self.profile is not None else _empty_preferences()
        # The user's frequencies (the frequencies policy's evidence): rebuilt from the
        # profile's history when another writer changed it, else kept up to date here.
        self._frequencies = None if self.profile is not None else _empty_frequencies()
        self._frequencies_of: int | None = None      # the profile revision they are of
        # Most recently used last; bounded like the engine's own caches.
        self._prepared: OrderedDict[tuple, _Prepared] = OrderedDict()

    # -- scenes ---------------------------------------------------------------------------

    @staticmethod
    def _open_profile(profile, learner):
        if profile is None:
            return None
        if isinstance(profile, (str, Path)):
            from intent.profile import Profile
            return Profile.open(profile, learner)
        if learner is not None:
            raise IntentError("Reasoner: an opened Profile brings its own learner; pass the "
                              "learner to Profile.open, or pass the profile's path")
        return profile

    @property
    def learner(self):
        """The habit learner: the profile's, else this Reasoner's own (in memory)."""
        return self.profile.learner if self.profile is not None else self._learner

    @property
    def preferences(self):
        """The learned action preferences: the profile's, else this Reasoner's own."""
        return self.profile.preferences if self.profile is not None else self._preferences

    @property
    def frequencies(self):
        """The user's frequencies since the user last changed
        (:class:`intent.frequencies.UserFrequencies`), from every answer of the profile's
        history in order, else from this Reasoner's own answers."""
        if self.profile is None:
            return self._frequencies
        revision = self.profile.revision      # every save of the file counts one up
        if self._frequencies is None or self._frequencies_of != revision:
            from intent.frequencies import UserFrequencies
            self._frequencies = UserFrequencies.from_history(self.profile.history)
            self._frequencies_of = revision
        return self._frequencies

    def load_scene(self, path) -> object:
        """A scene from a JSON file, validated against this Reasoner's rule base."""
        from intent.scene import Scene
        return Scene.from_json_file(path, self.rulebase)

    def scene(self, scene) -> object:
        """``scene`` as a :class:`intent.scene.Scene` (dicts are validated; SceneError)."""
        from intent.scene import Scene
        if isinstance(scene, Scene):
            return scene
        if isinstance(scene, Mapping):
            return Scene.from_dict(scene, self.rulebase)
        raise SceneError(f"scene: expected a dict in the SPEC §8 JSON form or a Scene, "
                         f"got {type(scene).__name__}")

    @staticmethod
    def structure(scene) -> tuple:
        """The cache key: objects in attention order with the names of their parts."""
        return tuple((o.name, tuple(sorted(o.parts))) for o in scene.objects)

    @_serialised
    def _prepare(self, scene) -> _Prepared:
        key = self.structure(scene)
        prepared = self._prepared.get(key)
        if prepared is None:
            compiled = self.engine.compile(scene)
            priors = compiled.evaluate(None)
            prepared = _Prepared(compiled, list(self.engine.fusion_instances(scene)), priors,
                                 _group_priors(priors, tuple(scene.group)))
            self._prepared[key] = prepared
            while len(self._prepared) > max(1, self.engine.max_cached):
                self._prepared.popitem(last=False)
        else:
            self._prepared.move_to_end(key)
        return prepared

    # -- habits ---------------------------------------------------------------------------

    def groups(self, scene) -> list[tuple]:
        """The focus group and every single object of the scene (engine's task groups)."""
        groups = [tuple(scene.group)]
        groups += [(o.name,) for o in scene.objects if (o.name,) != groups[0]]
        return groups

    @_serialised
    def habits(self, scene) -> dict[tuple, float]:
        """``{(group, task): p}`` of what this user has learned for the scene's groups."""
        out = {}
        for group in self.groups(scene):
            for task, p in self.learner.probabilities(group).items():
                out[(group, task)] = float(p)
        return out

    @_serialised
    def feedback_count(self, group: tuple) -> int:
        """How many feedbacks the learner has for ``group`` (for the habit reliability)."""
        return int(self.learner.feedback_count(group))

    @_serialised
    def user_evidence(self, group: tuple, priors: Mapping[str, float] | None = None
                      ) -> fused_reasoning.UserEvidence:
        """What the user said about ``group``: feedbacks, accepted tasks, action preferences
        (the group's and its tasks' ways), and the user's frequencies over the group's tasks
        (``priors``: its class priors {task: p}; None: the tasks of the group's last answer)
        with the current evidence."""
        model = self.frequencies
        frequencies = model.frequencies(group, priors or None) or None
        return fused_reasoning.UserEvidence(self.feedback_count(group),
                                            self.learner.acceptances(group),
                                            self.preferences.counts(group),
                                            frequencies, model.current(group),
                                            ways=self.preferences.ways(group),
                                            way_answers=self.preferences.answers(group))

    # -- ranking --------------------------------------------------------------------------

    @_serialised
    def rank(self, scene, mode: str = "fused") -> list[dict]:
        """SPEC §8 candidate dicts, best first."""
        if mode == "fused":
            return fused_reasoning.candidate_dicts(self.rank_fused(scene))
        scene = self.scene(scene)
        prepared = self._prepare(scene)
        marginals = prepared.compiled.evaluate(self.habits(scene))
        if mode == "task":
            from intent.reasoning import task as task_reasoning
            return task_reasoning.rank(scene, marginals, rng=self.rng)
        if mode == "action":
            from intent.reasoning import action as action_reasoning
            return action_reasoning.rank(scene, marginals, rng=self.rng)
        raise IntentError(f"mode {mode!r}: expected one of {', '.join(MODES)}")

    @_serialised
    def rank_fused(self, scene) -> list[fused_reasoning.FusedCandidate]:
        """The fused candidates with their evidence (what ``--explain`` prints), best first."""
        scene = self.scene(scene)
        prepared = self._prepare(scene)
        habits = self.habits(scene)
        marginals = prepared.compiled.evaluate(habits)
        group = tuple(scene.group)
        return fused_reasoning.rank_fused(
            prepared.instances, scene, marginals, rng=self.rng, policy=self.policy,
            feedback_counts={group: self.feedback_count(group)}, learned=habits.keys(),
            mp_form=self.mp_form, priors=prepared.priors,
            user=self.user_evidence(group, prepared.group_priors))

    def unsure(self, candidates) -> bool:
        """True when the best candidate's (signed) μ is below the threshold."""
        return fused_reasoning.is_unsure(candidates, self.unsure_mu)

    # -- learning -------------------------------------------------------------------------

    @_serialised
    def priors(self, scene) -> dict[str, float]:
        """The class priors ``{task: p}`` of the focus group (no habits): the learner's
        starting point when it starts from the prior, and the set of the group's tasks."""
        return dict(self._prepare(self.scene(scene)).group_priors)

    @_serialised
    def feedback(self, scene, accepted, refused=()) -> dict:
        """The user said yes to ``accepted`` (a candidate dict or a task name).

        One time-step of the habit learner for the focus group (accepted task 1, every other
        task of the group 0) and of the action preferences (the accepted sequence's
        part–actions accepted; those of the ``refused`` candidate dicts of the same task that
        it does not use refused), then the profile is saved.  A task name whose group has
        several sequences for it teaches the habit only.  Returns a report:
        ``{"group", "task", "priors", "before", "after", "actions", "saved"}`` (the group's
        class priors, its learned probabilities before (empty if none) and after, the
        accepted part–actions; ``saved`` is the profile path or None).
        """
        scene = self.scene(scene)
        group = tuple(scene.group)
        task = accepted["task"] if isinstance(accepted, Mapping) else accepted
        if isinstance(accepted, Mapping) and tuple(accepted.get("objects", group)) != group:
            raise IntentError(f"feedback: the candidate is for {'+'.join(accepted['objects'])}, "
                              f"the scene's focus group is {'+'.join(group)}")
        priors = self.priors(scene)
        if task not in priors:
            raise IntentError(f"feedback: task {task!r} is not a task of "
                              f"{'+'.join(group)} (its tasks: {', '.join(priors)})")
        actions, no = self._sequences(scene, accepted, task, refused)
        before = dict(self.learner.probabilities(group))
        if self.profile is not None:
            frequencies = self.frequencies            # up to date with the file before
            revision = self.profile.revision
            # learn, append to the history and save atomically, under the profile's lock
            after = dict(self.profile.record(group, priors, task, actions, no))
            saved = str(self.profile.path)
            if self.profile.revision == revision + 1:   # no other writer's save came in
                frequencies.update(group, priors, task)
                self._frequencies_of = self.profile.revision
        else:
            after = dict(self.learner.update(group, priors, task))
            if actions:
                self._preferences.update(group, task, actions, no)
            self._frequencies.update(group, priors, task)
            saved = None
        return {"group": list(group), "task": task, "priors": priors, "before": before,
                "after": after, "actions": [list(a) for a in actions], "saved": saved}

    def _sequences(self, scene, accepted, task, refused) -> tuple[tuple, list]:
        """The accepted sequence's part–actions, and those of the same-task refusals."""
        instances = [i for i in self._prepare(scene).instances if i.task == task]
        rule = accepted.get("rule") if isinstance(accepted, Mapping) else None
        chosen = [i for i in instances if i.rule == rule] if rule else instances
        if len(chosen) != 1:
            return (), []
        no = [i.actions for i in instances for r in refused
              if isinstance(r, Mapping) and r.get("rule") == i.rule != chosen[0].rule]
        return chosen[0].actions, no

    # -- why (not) ------------------------------------------------------------------------

    @_serialised
    def why(self, scene, task: str) -> dict:
        """Why ``task`` is or is not proposed for the scene's focus group, as data: its
        rank, interval and chain of evidence, or the reason it is not a candidate (see
        :mod:`intent.review.why`)."""
        from intent.review.why import why
        return why(self, scene, task)

    # -- export ---------------------------------------------------------------------------

    @_serialised
    def export(self, scene) -> str:
        """The complete ProbLog program for ``scene`` with this user's learned habits."""
        scene = self.scene(scene)
        return self.engine.export(scene, habits=self.habits(scene))


def _default_learner():
    """The default habit learner of :mod:`intent.habits` (a new profile's)."""
    from intent.habits import make_learner
    return make_learner()


def _group_priors(priors, group: tuple) -> dict[str, float]:
    """{task: p} of ``group``'s tasks in the habit-free marginals ``priors``."""
    return {task: p for (g, task), p in priors.tasks.items() if g == group and p > 0.0}


def _empty_frequencies():
    from intent.frequencies import UserFrequencies
    return UserFrequencies()


def _empty_preferences():
    from intent.preferences import ActionPreferences
    return ActionPreferences()


__all__ = ["Reasoner", "MODES"]
