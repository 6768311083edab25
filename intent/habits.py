r"""Learners of a user's task habits: per object group and task, a probability learned from
yes/no feedback (SPEC §5, paper §3.1.4).

A *time-step* is one record of the user's life: the system proposed tasks for an object group
(one object, or an attention-ordered pair) until the user accepted one. The learner sees it as
``update(group, priors, accepted)``: the accepted task gets feedback F = 1, every other task
of the group F = 0 (the paper's one-hot records), and each (group, task) keeps its history of
F in time order. ``priors`` are the rule base's class probabilities of the group's tasks (what
the engine would use with nothing learned); they name the group's tasks and may seed the
learned values.

Learners (the registry :data:`LEARNERS`, :func:`make_learner`):

``"eq2"`` — :class:`Eq2Learner`, the paper's Eq. 2, the default (SPEC §5):

.. math::
   p \leftarrow (1-\alpha)\,p + \alpha\,\frac{\sum_{i=1}^{n} w_i F_i}{\sum_{i=1}^{n} w_i},
   \qquad w_i = \frac{1}{i+1},

over the task's n feedbacks so far, with i = 1 the most recent (``order="recent-first"``, a
time decay) or the oldest (``order="oldest-first"``); the paper does not say which.

``"dirichlet"`` — :class:`DirichletLearner`: the predictive probability of a categorical
habit under a Dirichlet prior, with exponential forgetting so that it follows a change of
habits. The rule base's priors are the prior's mean, worth ``prior_strength`` feedbacks:

.. math::
   c_t \leftarrow \lambda\,c_t + F_t,\qquad
   p_t = \frac{c_t + s\,\pi_t}{\sum_u c_u + s},\qquad \pi_t = \frac{\mathrm{prior}_t}{\sum_u \mathrm{prior}_u}.

With no feedback it ranks by the affordance priors (cold start); after n feedbacks the data
weigh :math:`\sum c/(\sum c + s)`, which grows towards :math:`1/(1 + s(1-\lambda))` — the habits
dominate once learned. ``"dirichlet-mix"`` — :class:`DirichletMixtureLearner`: several such
forgetting rates at once, mixed by how well each has predicted the user.

``"changepoint"`` — :class:`ChangepointLearner`: the same Dirichlet predictive
without forgetting, over the records since the user's habits last changed, the change found
by Bayesian online changepoint detection (Adams & MacKay 2007). A stable habit is learned
from all of its records; a new one (another user of the chair, a new routine) takes over
within a few records of the change.

Every learner is serialisable (``to_dict`` / :meth:`Learner.from_dict`) so that a profile can
hold it (:mod:`intent.profile`). Learners know no object or task names: they learn whatever
groups and tasks they are given.
"""
from __future__ import annotations

import math
from abc import ABC, abstractmethod
from typing import ClassVar, Iterable, Mapping

from intent.errors import IntentError

Group = tuple  # tuple[str, ...]: object names in attention order


def as_group(group) -> Group:
    """A group as a tuple of object names: from a tuple/list, or a ``"knife+table"`` string."""
    if isinstance(group, str):
        names = tuple(group.split("+"))
    else:
        try:
            names = tuple(group)
        except TypeError:
            raise IntentError(f"object group must be a name, 'a+b' or a tuple of names, "
                              f"got {group!r}") from None
    if not names or not all(isinstance(n, str) and n and "+" not in n for n in names):
        raise IntentError(f"object group must be non-empty object names, got {group!r}")
    return names


def group_key(group) -> str:
    """The ``"knife+table"`` spelling of a group (CSV files and profile keys)."""
    return "+".join(as_group(group))


def _check_priors(group: Group, priors: Mapping[str, float]) -> dict[str, float]:
    if not isinstance(priors, Mapping) or not priors:
        raise IntentError(f"group {group_key(group)}: priors must be a non-empty mapping "
                          "{task: probability}")
    out = {}
    for task, p in priors.items():
        if not isinstance(task, str) or not task:
            raise IntentError(f"group {group_key(group)}: task names must be strings, got {task!r}")
        try:
            x = float(p)
        except (TypeError, ValueError):
            x = float("nan")
        # ProbLog marginals may be 1 + 2e-16: clip rounding noise, refuse the rest
        if not math.isfinite(x) or x < -1e-9 or x > 1 + 1e-9:
            raise IntentError(f"group {group_key(group)}: prior of {task!r} must be in [0, 1], "
                              f"got {p!r}")
        out[task] = min(1.0, max(0.0, x))
    return out


class Learner(ABC):
    """What every habit learner offers (see the module docstring).

    Subclasses set :attr:`name`, implement :meth:`_learn` (one time-step, after the histories
    were appended), :meth:`probabilities`, :meth:`options` and the state (de)serialisation.
    """

    name: ClassVar[str]

    def __init__(self):
        # group -> task -> feedback history in time order, as a list of 0/1
        self._history: dict[Group, dict[str, list[int]]] = {}
        self._steps: dict[Group, int] = {}
        # group -> task -> times accepted (the ones of its history), kept for the rankings
        self._accepted: dict[Group, dict[str, int]] = {}

    # --- the contract -------------------------------------------------------------------
    def update(self, group, priors: Mapping[str, float], accepted: str) -> dict[str, float]:
        """One time-step: ``accepted`` gets F = 1, every other task of ``priors`` F = 0.

        Returns the group's learned probabilities after the step.
        """
        group = as_group(group)
        priors = _check_priors(group, priors)
        if accepted not in priors:
            raise IntentError(f"group {group_key(group)}: accepted task {accepted!r} is not one "
                              f"of its tasks ({', '.join(priors)})")
        history = self._history.setdefault(group, {})
        for task in priors:
            history.setdefault(task, []).append(1 if task == accepted else 0)
        self._steps[group] = self._steps.get(group, 0) + 1
        counts = self._accepted.setdefault(group, {})
        counts[accepted] = counts.get(accepted, 0) + 1
        self._learn(group, priors, accepted)
        return self.probabilities(group)

    @abstractmethod
    def _learn(self, group: Group, priors: dict[str, float], accepted: str) -> None:
        """Update the learned state of ``group`` for the step just appended to the histories."""

    @abstractmethod
    def probabilities(self, group) -> dict[str, float]:
        """``{task: p}`` learned for ``group``; ``{}`` when nothing is learned for it."""

    @abstractmethod
    def options(self) -> dict:
        """The constructor options (JSON-serialisable), so ``make_learner(name, **options)``
        rebuilds an equal, empty learner."""

    def history(self, group, task: str) -> tuple[int, ...]:
        """The feedback history F of (group, task), oldest first."""
        return tuple(self._history.get(as_group(group), {}).get(task, ()))

    def feedback_count(self, group) -> int:
        """How many time-steps ``group`` has seen."""
        return self._steps.get(as_group(group), 0)

    def feedback_counts(self) -> dict[Group, int]:
        """``{group: time-steps seen}`` for every group with feedback."""
        return dict(self._steps)

    def acceptances(self, group) -> dict[str, int]:
        """``{task: times accepted}`` of ``group`` (the ones of each history; {} if none)."""
        return dict(self._accepted.get(as_group(group), {}))

    def groups(self) -> tuple[Group, ...]:
        """The groups with something learned, in the order first seen."""
        return tuple(self._history)

    def habits(self) -> dict[tuple[Group, str], float]:
        """``{(group, task): p}`` for everything learned: the engine's ``habits=`` argument."""
        return {(g, t): p for g in self._history for t, p in self.probabilities(g).items()}

    def describe(self) -> str:
        """``eq2(alpha=0.1, initial=0.1, order='recent-first')``: name and options."""
        return f"{self.name}(" + ", ".join(f"{k}={v!r}" for k, v in self.options().items()) + ")"

    # --- serialisation ------------------------------------------------------------------
    def to_dict(self) -> dict:
        """JSON-ready: ``{"name", "options", "groups": {key: {"steps", "tasks": {task:
        {"history": "0110…", **state}}}}}``."""
        groups = {}
        for group, tasks in self._history.items():
            state = self._task_state(group)
            groups[group_key(group)] = {
                "steps": self._steps.get(group, 0),
                "tasks": {t: {"history": "".join(map(str, h)), **state.get(t, {})}
                          for t, h in tasks.items()},
                **self._group_state(group),
            }
        return {"name": self.name, "options": self.options(), "groups": groups}

    @classmethod
    def from_dict(cls, d: Mapping) -> "Learner":
        """Rebuild any registered learner from :meth:`to_dict`; raises :class:`IntentError`
        naming the bad field."""
        if not isinstance(d, Mapping):
            raise IntentError("learner: expected an object with name, options, groups")
        name = d.get("name")
        if name not in LEARNERS:
            raise IntentError(f"learner.name: unknown learner {name!r} (known: {', '.join(LEARNERS)})")
        options = d.get("options", {})
        if not isinstance(options, Mapping):
            raise IntentError("learner.options: expected an object")
        learner = make_learner(name, **options)
        if cls is not Learner and not isinstance(learner, cls):
            raise IntentError(f"learner.name: {name!r} is not a {cls.__name__}")
        groups = d.get("groups", {})
        if not isinstance(groups, Mapping):
            raise IntentError("learner.groups: expected an object")
        for key, g in groups.items():
            where = f"learner.groups.{key}"
            group = as_group(key)
            if not isinstance(g, Mapping) or not isinstance(g.get("tasks"), Mapping):
                raise IntentError(f"{where}: expected an object with tasks")
            steps = g.get("steps")
            if not isinstance(steps, int) or isinstance(steps, bool) or steps < 0:
                raise IntentError(f"{where}.steps: expected a count, got {steps!r}")
            histories = {}
            for task, t in g["tasks"].items():
                h = t.get("history") if isinstance(t, Mapping) else None
                if not isinstance(h, str) or set(h) - {"0", "1"} or len(h) > steps:
                    raise IntentError(f"{where}.tasks.{task}.history: expected a string of 0/1 "
                                      f"no longer than steps={steps}")
                histories[task] = [int(c) for c in h]
            learner._history[group] = histories
            learner._steps[group] = steps
            learner._accepted[group] = {t: sum(h) for t, h in histories.items() if sum(h)}
            try:
                learner._load_state(group, g)
            except (KeyError, TypeError, ValueError) as exc:
                raise IntentError(f"{where}: bad learner state ({exc})") from None
        return learner

    def _task_state(self, group: Group) -> dict[str, dict]:
        return {}

    def _group_state(self, group: Group) -> dict:
        return {}

    @abstractmethod
    def _load_state(self, group: Group, g: Mapping) -> None:
        """Restore the learned state of ``group`` from its :meth:`to_dict` entry ``g``."""


def _unit(value, what: str) -> float:
    try:
        x = float(value)
    except (TypeError, ValueError, OverflowError):
        x = float("nan")
    # rounding noise within 1e-9 of [0, 1] is clipped (a stored p of 1.0000000000000002
    # is a probability of 1), the rest refused
    if not -1e-9 <= x <= 1.0 + 1e-9:
        raise IntentError(f"{what} must be in [0, 1], got {value!r}")
    return min(1.0, max(0.0, x))


def _strength(value, what: str) -> float:
    """A Dirichlet prior's strength: a finite number > 0 (IntentError naming ``what``)."""
    try:
        x = float(value)
    except (TypeError, ValueError):
        x = float("nan")
    if not (x > 0.0 and math.isfinite(x)):
        raise IntentError(f"{what} must be > 0, got {value!r}")
    return x


def run_lengths(hypotheses: list, afresh, max_runs: int) -> list:
    """Changepoint hypotheses ``[[weight, state], ...]`` (shortest segment first) after an
    update: normalised, those below 1e-9 of the weight dropped, the ``max_runs`` likeliest
    kept in their order and normalised again; ``[[1.0, afresh]]`` when none predicted the
    answer (total weight 0)."""
    z = math.fsum(w for w, _ in hypotheses)
    if not z > 0:                       # nothing predicted this answer: start afresh
        hypotheses, z = [[1.0, afresh]], 1.0
    kept = [[w / z, c] for w, c in hypotheses if w / z >= 1e-9]
    if len(kept) > max_runs:            # the likeliest, still shortest first
        top = sorted(range(len(kept)), key=lambda k: -kept[k][0])[:max_runs]
        kept = [kept[k] for k in sorted(top)]
    z = math.fsum(w for w, _ in kept)
    return [[w / z, c] for w, c in kept]


def dirichlet_predictive(counts: Mapping[str, float], task: str, mean: Mapping[str, float],
                         strength: float, n: float | None = None) -> float:
    """P(task | counts) under the Dirichlet(s·π) prior: (c_t + s·π_t) / (n + s), with
    π ``mean``, s ``strength`` and n the counts' total (given when already known)."""
    if n is None:
        n = math.fsum(counts.values())
    return (counts.get(task, 0.0) + strength * mean.get(task, 0.0)) / (n + strength)


def predictive_mixture(hypotheses, mean: Mapping[str, float], strength: float
                       ) -> dict[str, float]:
    """Σ_r w_r · P(t | c_r) for every task t of ``mean``: the changepoint hypotheses'
    ``[[w_r, c_r], ...]`` Dirichlet predictives (:func:`dirichlet_predictive`) mixed."""
    out = dict.fromkeys(mean, 0.0)
    for w, counts in hypotheses:
        n = math.fsum(counts.values())
        for t in out:
            out[t] += w * dirichlet_predictive(counts, t, mean, strength, n)
    return out


def _prior_mean(priors: Mapping[str, float]) -> dict[str, float]:
    """π: the priors normalised to a distribution (uniform when they are all zero)."""
    total = math.fsum(priors.values())
    if total > 0:
        return {t: p / total for t, p in priors.items()}
    return {t: 1.0 / len(priors) for t in priors}


class Eq2Learner(Learner):
    """The paper's Eq. 2 (module docstring): ``alpha`` the learning rate, ``initial`` the
    starting p of every task (a number, or ``"prior"`` for the rule base's prior), ``order``
    which end of the history gets w_1 = 1/2."""

    name = "eq2"
    ORDERS = ("recent-first", "oldest-first")

    def __init__(self, alpha: float = 0.1, initial: float | str = 0.1,
                 order: str = "recent-first"):
        super().__init__()
        self.alpha = _unit(alpha, "eq2 alpha")
        if initial != "prior":
            initial = _unit(initial, "eq2 initial (a probability or 'prior')")
        self.initial = initial
        if order not in self.ORDERS:
            raise IntentError(f"eq2 order must be one of {self.ORDERS}, got {order!r}")
        self.order = order
        self._p: dict[Group, dict[str, float]] = {}
        self._weight_sums = [0.0]

    def options(self) -> dict:
        return {"alpha": self.alpha, "initial": self.initial, "order": self.order}

    def weighted_feedback(self, history: Iterable[int]) -> float:
        """Σ w_i F_i / Σ w_i with w_i = 1/(i+1), i = 1 at the end :attr:`order` names."""
        h = list(history)
        n = len(h)
        if n == 0:
            return 0.0
        # Only the ones contribute to the numerator: with one accepted task per time-step
        # the whole group costs O(n) per step, not O(n · tasks).
        if self.order == "recent-first":
            num = math.fsum(1.0 / (n - j + 1) for j, f in enumerate(h) if f)  # i = n - j
        else:
            num = math.fsum(1.0 / (j + 2) for j, f in enumerate(h) if f)      # i = j + 1
        # fsum's numerator and the running sum of the weights round differently: an
        # all-ones history can give 1 + 2e-16, which Eq. 2 would carry into p
        return min(1.0, num / self._weight_sum(n))

    def _weight_sum(self, n: int) -> float:
        # Σ_{i=1..n} 1/(i+1), cached as the histories grow
        sums = self._weight_sums
        while len(sums) <= n:
            sums.append(sums[-1] + 1.0 / (len(sums) + 1))
        return sums[n]

    def _learn(self, group, priors, accepted):
        learned = self._p.setdefault(group, {})
        for task in priors:
            p = learned.get(task)
            if p is None:
                p = priors[task] if self.initial == "prior" else self.initial
            avg = self.weighted_feedback(self._history[group][task])
            learned[task] = (1.0 - self.alpha) * p + self.alpha * avg

    def probabilities(self, group) -> dict[str, float]:
        return dict(self._p.get(as_group(group), {}))

    def _task_state(self, group):
        return {t: {"p": p} for t, p in self._p.get(group, {}).items()}

    def _load_state(self, group, g):
        self._p[group] = {t: _unit(s["p"], f"{t}.p") for t, s in g["tasks"].items()}


class DirichletMixtureLearner(Learner):
    r"""Dirichlet counts under several forgetting rates at once, mixed by how well each has
    predicted this user (module docstring, ``"dirichlet-mix"``).

    Expert e keeps counts with its own decay λ_e and predicts
    :math:`p_{e,t} = (c_{e,t} + s\pi_t)/(\sum_u c_{e,u} + s)`. The mixture predicts
    :math:`p_t = \sum_e w_e\,p_{e,t}`. After each time-step the weights are the Bayesian
    posterior, :math:`w_e \propto w_e\,p_{e,\mathrm{accepted}}` (the probability the expert gave
    the task the user then chose), followed by a fixed share η spread evenly,
    :math:`w \leftarrow (1-\eta)w + \eta/E`, so that no expert is ever written off and a
    change of habits (another user, a new routine) is picked up by the fast-forgetting expert
    within a few steps, while a stable habit is predicted by the no-forgetting one.
    """

    name = "dirichlet-mix"

    def __init__(self, decays=(1.0, 0.95, 0.8), prior_strength: float = 1.0,
                 share: float = 0.02):
        super().__init__()
        try:
            decays = tuple(decays)
        except TypeError:
            raise IntentError(f"{self.name} decays must be a list of rates in [0, 1], "
                              f"got {decays!r}") from None
        if not decays:
            raise IntentError(f"{self.name} decays must not be empty")
        self.decays = tuple(_unit(d, f"{self.name} decay") for d in decays)
        self.prior_strength = _strength(prior_strength, f"{self.name} prior_strength")
        self.share = _unit(share, f"{self.name} share")
        # group -> task -> one discounted count per expert
        self._counts: dict[Group, dict[str, list[float]]] = {}
        self._weights: dict[Group, list[float]] = {}
        self._mean: dict[Group, dict[str, float]] = {}  # normalised priors of the last step

    def options(self) -> dict:
        return {"decays": list(self.decays), "prior_strength": self.prior_strength,
                "share": self.share}

    def _expert_predictions(self, group: Group) -> list[dict[str, float]]:
        mean = self._mean[group]
        counts = self._counts.get(group, {})
        s = self.prior_strength
        out = []
        for e in range(len(self.decays)):
            c = {t: counts[t][e] if t in counts else 0.0 for t in mean}
            den = math.fsum(c.values()) + s
            out.append({t: (c[t] + s * m) / den for t, m in mean.items()})
        return out

    def _learn(self, group, priors, accepted):
        n_experts = len(self.decays)
        mean = _prior_mean(priors)
        if group in self._mean:
            # weigh the experts by the probability they gave the accepted task beforehand
            # the prediction made before this step: the old prior mean, new tasks from the new one
            self._mean[group] = {**mean, **self._mean[group]}
            predicted = [pred.get(accepted, 0.0) for pred in self._expert_predictions(group)]
            w = [wi * pi for wi, pi in zip(self._weights[group], predicted)]
            z = math.fsum(w)
            if z > 0:
                w = [wi / z for wi in w]
                self._weights[group] = [(1 - self.share) * wi + self.share / n_experts
                                        for wi in w]
        else:
            self._weights[group] = [1.0 / n_experts] * n_experts
        self._mean[group] = mean
        counts = self._counts.setdefault(group, {})
        for task in priors:
            old = counts.get(task, [0.0] * n_experts)
            hit = 1.0 if task == accepted else 0.0
            counts[task] = [lam * c + hit for lam, c in zip(self.decays, old)]

    def probabilities(self, group) -> dict[str, float]:
        group = as_group(group)
        if group not in self._mean:
            return {}
        out = dict.fromkeys(self._mean[group], 0.0)
        for w, pred in zip(self._weights[group], self._expert_predictions(group)):
            for t, p in pred.items():
                out[t] += w * p
        return {t: min(1.0, p) for t, p in out.items()}

    def expert_weights(self, group) -> tuple[float, ...]:
        """The current mixture weights w_e, in the order of :attr:`decays`."""
        return tuple(self._weights.get(as_group(group), ()))

    def _task_state(self, group):
        counts, mean = self._counts.get(group, {}), self._mean.get(group, {})
        return {t: {"counts": list(counts.get(t, [])), "mean": mean[t]} for t in mean}

    def _group_state(self, group):
        return {"weights": list(self._weights.get(group, []))}

    def _load_state(self, group, g):
        n_experts = len(self.decays)
        weights = [float(w) for w in g["weights"]]
        if len(weights) != n_experts or any(not 0 <= w <= 1 for w in weights):
            raise ValueError(f"weights must be {n_experts} numbers in [0, 1]")
        counts, mean = {}, {}
        for t, st in g["tasks"].items():
            c = [float(x) for x in st["counts"]]
            if len(c) != n_experts or any(not (x >= 0 and math.isfinite(x)) for x in c):
                raise ValueError(f"{t}.counts must be {n_experts} counts >= 0")
            counts[t] = c
            mean[t] = _unit(st["mean"], f"{t}.mean")
        self._weights[group], self._counts[group], self._mean[group] = weights, counts, mean


class DirichletLearner(DirichletMixtureLearner):
    """Dirichlet counts with one forgetting rate (module docstring, ``"dirichlet"``): the
    mixture with a single expert."""

    name = "dirichlet"

    def __init__(self, decay: float = 0.97, prior_strength: float = 1.0):
        super().__init__(decays=(decay,), prior_strength=prior_strength, share=0.0)

    def options(self) -> dict:
        return {"decay": self.decays[0], "prior_strength": self.prior_strength}


class ChangepointLearner(Learner):
    r"""Dirichlet counts since the user's habits last changed, the change found by Bayesian
    online changepoint detection (module docstring, ``"changepoint"``).

    The records of a group are segments, each drawn from its own categorical habit; a new
    segment starts before any step with probability ``hazard`` H. Hypothesis r says the
    current segment is the last r steps, with counts :math:`c_r`; its weight is
    :math:`P(r \mid F_{1:t})` (Adams & MacKay 2007). After the user accepts task a:

    .. math::
       w_{r+1} \propto w_r\,(1-H)\,\frac{c_{r,a} + s\pi_a}{n_r + s},\qquad
       w_{1} \propto H\,\pi_a \sum_r w_r,

    and the learned habit is the mixture of the segments' Dirichlet predictives,
    :math:`p_t = \sum_r w_r\,(c_{r,t} + s\pi_t)/(n_r + s)`, π the rule base's normalised
    priors worth ``prior_strength`` s feedbacks. A stable habit is estimated from all of its
    records (no forgetting); after a change of habits the weight moves to the segment that
    began at the change within a few steps. Hypotheses below ``1e-9`` of the weight are
    dropped, and of the rest the ``max_runs`` likeliest kept.
    """

    name = "changepoint"

    def __init__(self, hazard: float = 0.002, prior_strength: float = 3.0,
                 max_runs: int = 100):
        super().__init__()
        self.hazard = _unit(hazard, f"{self.name} hazard")
        self.prior_strength = _strength(prior_strength, f"{self.name} prior_strength")
        if not isinstance(max_runs, int) or isinstance(max_runs, bool) or max_runs < 1:
            raise IntentError(f"{self.name} max_runs must be a count >= 1, got {max_runs!r}")
        self.max_runs = max_runs
        # group -> hypotheses [weight, {task: count}], the shortest segment first
        self._runs: dict[Group, list[list]] = {}
        self._mean: dict[Group, dict[str, float]] = {}

    def options(self) -> dict:
        return {"hazard": self.hazard, "prior_strength": self.prior_strength,
                "max_runs": self.max_runs}

    def _learn(self, group, priors, accepted):
        mean = _prior_mean(priors)
        runs = self._runs.get(group)
        if runs is None:
            self._mean[group] = mean
            self._runs[group] = [[1.0, {accepted: 1.0}]]
            return
        old = {**mean, **self._mean[group]}
        h = self.hazard
        grown = []
        for w, counts in runs:
            joint = w * dirichlet_predictive(counts, accepted, old, self.prior_strength)
            c = dict(counts)
            c[accepted] = c.get(accepted, 0.0) + 1.0
            grown.append([joint * (1.0 - h), c])
        fresh = [h * old.get(accepted, 0.0) * math.fsum(w for w, _ in runs), {accepted: 1.0}]
        self._runs[group] = run_lengths([fresh, *grown], {accepted: 1.0}, self.max_runs)
        self._mean[group] = mean

    def probabilities(self, group) -> dict[str, float]:
        group = as_group(group)
        mean = self._mean.get(group)
        if mean is None:
            return {}
        out = predictive_mixture(self._runs[group], mean, self.prior_strength)
        return {t: min(1.0, p) for t, p in out.items()}

    def segment_weights(self, group) -> tuple[tuple[int, float], ...]:
        """``((length, weight), ...)`` of the segment hypotheses, shortest first."""
        return tuple((round(math.fsum(c.values())), w)
                     for w, c in self._runs.get(as_group(group), ()))

    def _task_state(self, group):
        return {t: {"mean": m} for t, m in self._mean.get(group, {}).items()}

    def _group_state(self, group):
        return {"runs": [[w, dict(c)] for w, c in self._runs.get(group, [])]}

    def _load_state(self, group, g):
        mean = {t: _unit(st["mean"], f"{t}.mean") for t, st in g["tasks"].items()}
        runs = []
        for w, counts in g["runs"]:
            w = float(w)
            if not 0.0 <= w <= 1.0:
                raise ValueError(f"runs weights must be in [0, 1], got {w!r}")
            c = {str(t): float(x) for t, x in counts.items()}
            if any(t not in mean or not (x >= 0 and math.isfinite(x)) for t, x in c.items()):
                raise ValueError("runs counts must be counts >= 0 of the group's tasks")
            runs.append([w, c])
        if not runs or len(runs) > self.max_runs:
            raise ValueError(f"runs must be 1 to {self.max_runs} hypotheses")
        self._runs[group], self._mean[group] = runs, mean


#: name -> learner class.
LEARNERS: dict[str, type[Learner]] = {
    "eq2": Eq2Learner,
    "dirichlet": DirichletLearner,
    "dirichlet-mix": DirichletMixtureLearner,
    "changepoint": ChangepointLearner,
}
#: The learner a new profile or Reasoner gets: Eq. 2, which reproduces the paper (SPEC §5);
#: the others are named options (``make_learner("changepoint")``).
DEFAULT_LEARNER = "eq2"


def make_learner(name: str = DEFAULT_LEARNER, **options) -> Learner:
    """A fresh learner by registry name; bad names or options raise :class:`IntentError`."""
    cls = LEARNERS.get(name)
    if cls is None:
        raise IntentError(f"unknown habit learner {name!r} (known: {', '.join(LEARNERS)})")
    try:
        return cls(**options)
    except TypeError as exc:
        raise IntentError(f"habit learner {name!r}: bad options {options!r} ({exc})") from None
