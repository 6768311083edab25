r"""The user's own frequencies: what this user chose for each object group since the user last
changed, the change found across all of the user's answers.

A habit learner (:mod:`intent.habits`) learns each group from that group's answers alone. A
change of the user — another person at the chair, a new routine — shows in every group at
once, and a model that watches the whole answer stream finds it from the answers about the
other objects before the focus group has shown it. :class:`UserFrequencies` is Bayesian
online changepoint detection (Adams & MacKay 2007, "Bayesian online changepoint detection",
arXiv:0710.3742) on the user's stream of answers, one change point for the user:

* hypothesis r says the user's current habits began r answers ago, with weight w_r;
* within it each group's choices are categorical, under a Dirichlet prior whose mean is the
  rule base's normalised class priors π_g of the group's tasks, worth s answers
  (``prior_strength``); c_{r,g,t} counts the acceptances of task t of g in the hypothesis;
* before each answer the user changes with probability H (``hazard``).

After the user accepts task a of group g:

.. math::
   w_{r+1} \propto w_r\,(1-H)\,\frac{c_{r,g,a} + s\,\pi_{g,a}}{n_{r,g} + s},\qquad
   w_{1} \propto H\,\pi_{g,a} \sum_r w_r ,

and the frequencies of group g are the mixture of the hypotheses' predictives, with the
user's *current evidence* about g the expected number of its answers since the last change:

.. math::
   u_g(t) = \sum_r w_r\,\frac{c_{r,g,t} + s\,\pi_{g,t}}{n_{r,g} + s},\qquad
   \bar n_g = \sum_r w_r\, n_{r,g}.

With no answer about g, u_g = π_g and n̄_g = 0 (the rule base orders, the cold start); a
stable user's n̄_g grows with every answer about g; after a change, n̄_g falls back towards
the answers given since. The ``frequencies`` evidence policy
(:mod:`intent.reasoning.policy`) takes u_g as the user's evidence on the group's frame and
gives the rule base's affordances the reliability κ/(κ + n̄_g).

Hypotheses below ``1e-9`` of the weight are dropped, and of the rest the ``max_runs``
likeliest kept (:func:`intent.habits.run_lengths`, as the changepoint learner does). The
state is rebuilt from a profile's history (:meth:`from_history`), which keeps the answers in
the order the user gave them, so a profile needs no field for it. Like the learners, this
knows no object or task name.
"""
from __future__ import annotations

import math
from typing import Iterable, Mapping

from intent.errors import IntentError
from intent.habits import (Group, _check_priors, _prior_mean, _strength, _unit, as_group,
                           dirichlet_predictive, group_key, predictive_mixture, run_lengths)

#: The settings, chosen on the experiments' development seeds 100–119 (docs/experiments.md).
HAZARD = 0.001
PRIOR_STRENGTH = 10.0
MAX_RUNS = 100


class UserFrequencies:
    """The user's frequencies per group since the user last changed (module docstring)."""

    def __init__(self, hazard: float = HAZARD, prior_strength: float = PRIOR_STRENGTH,
                 max_runs: int = MAX_RUNS):
        self.hazard = _unit(hazard, "frequencies hazard")
        self.prior_strength = _strength(prior_strength, "frequencies prior_strength")
        if not isinstance(max_runs, int) or isinstance(max_runs, bool) or max_runs < 1:
            raise IntentError(f"frequencies max_runs must be a count >= 1, got {max_runs!r}")
        self.max_runs = max_runs
        # hypotheses [w_r, {group: {task: c_{r,g,t}}}], the shortest first
        self._runs: list[list] = [[1.0, {}]]
        self._mean: dict[Group, dict[str, float]] = {}   # π_g of each group answered
        self.answers = 0
        # u_g and n̄_g as read since the last answer: a ranking reads them every time,
        # an answer changes them
        self._read: dict[tuple, object] = {}

    @classmethod
    def from_history(cls, records: Iterable[Mapping], **options) -> "UserFrequencies":
        """The frequencies after the answers of ``records`` in order: mappings with ``group``,
        ``priors`` and ``task`` (a profile's history records, :mod:`intent.profile`)."""
        model = cls(**options)
        for r in records:
            model.update(r["group"], r["priors"], r["task"])
        return model

    def update(self, group, priors: Mapping[str, float], accepted: str) -> None:
        """The user accepted task ``accepted`` of ``group`` (``priors``: the group's class
        priors {task: p}, which name its tasks)."""
        group = as_group(group)
        priors = _check_priors(group, priors)
        if accepted not in priors:
            raise IntentError(f"group {group_key(group)}: accepted task {accepted!r} is not one "
                              f"of its tasks ({', '.join(priors)})")
        mean = _prior_mean(priors)
        h = self.hazard
        total = math.fsum(w for w, _ in self._runs)
        grown = []
        for w, counts in self._runs:
            joint = w * dirichlet_predictive(counts.get(group, {}), accepted, mean,
                                             self.prior_strength)
            c = dict(counts)
            g = dict(c.get(group, {}))
            g[accepted] = g.get(accepted, 0.0) + 1.0
            c[group] = g
            grown.append([joint * (1.0 - h), c])
        fresh = [h * mean[accepted] * total, {group: {accepted: 1.0}}]
        self._runs = run_lengths([fresh, *grown], {group: {accepted: 1.0}}, self.max_runs)
        self._mean[group] = mean
        self.answers += 1
        self._read.clear()

    def frequencies(self, group, priors: Mapping[str, float] | None = None) -> dict[str, float]:
        """u_g {task: probability}; the tasks are ``priors``' (default: those of the group's
        last answer). {} for a group never answered and no ``priors``."""
        group = as_group(group)
        mean = _prior_mean(_check_priors(group, priors)) if priors is not None \
            else self._mean.get(group)
        if mean is None:
            return {}
        key = ("u", group, tuple(mean.items()))
        if key not in self._read:
            self._read[key] = predictive_mixture(
                ((w, c.get(group, {})) for w, c in self._runs), mean, self.prior_strength)
        return dict(self._read[key])

    def current(self, group) -> float:
        """n̄_g: the expected number of the group's answers since the user last changed."""
        group = as_group(group)
        key = ("n", group)
        if key not in self._read:
            self._read[key] = math.fsum(w * math.fsum(c.get(group, {}).values())
                                        for w, c in self._runs)
        return self._read[key]

    def change_weights(self) -> tuple[tuple[int, float], ...]:
        """``((answers since the change, weight), ...)`` of the hypotheses, shortest first."""
        return tuple((round(math.fsum(math.fsum(g.values()) for g in c.values())), w)
                     for w, c in self._runs)


__all__ = ["HAZARD", "PRIOR_STRENGTH", "MAX_RUNS", "UserFrequencies"]
