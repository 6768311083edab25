"""Do the extra learners beat Eq. 2 on the interaction protocol (SPEC §6.2)?

A self-contained miniature of the protocol, so that this holds whatever the experiments
package does: simulated subjects with skewed task distributions over 2, 5 or 7 tasks (flat
priors, so no learner is helped by the rule base), trained for k time-steps, then the frozen
learner proposes on 10 test records; interactions = the true task's rank, ties broken at
random. "switch": 100 steps of another subject first (habit switching, paper Figs. 7-8).
Run with ``-s`` to see the table (docs/habits.md quotes it).
"""
import random
import statistics

import pytest

from intent.habits import make_learner

LEARNERS = {"eq2": ("eq2", {}), "eq2 oldest-first": ("eq2", {"order": "oldest-first"}),
            "dirichlet": ("dirichlet", {}), "dirichlet-mix": ("dirichlet-mix", {}),
            "changepoint": ("changepoint", {})}
STEPS = (5, 15, 50)


def interactions(probs, true, rng):
    s = probs[true]
    above = sum(1 for p in probs.values() if p > s)
    ties = sum(1 for p in probs.values() if p == s) - 1
    return 1 + above + rng.randint(0, ties)


def skewed(rng, tasks):
    w = sorted((rng.random() ** 2 for _ in tasks), reverse=True)
    order = tasks[:]
    rng.shuffle(order)
    return dict(zip(order, (x / sum(w) for x in w)))


def simulate(name, options, subjects=120, seed=2025):
    table = {}
    for s in range(subjects):
        rng = random.Random(seed * 1000 + s)
        tasks = [f"task{i}" for i in range(rng.choice([2, 5, 7]))]
        first, second = skewed(rng, tasks), skewed(rng, tasks)
        priors = dict.fromkeys(tasks, 0.5)

        def draw(dist):
            return rng.choices(list(dist), weights=list(dist.values()))[0]

        for phase, warmup in (("initial", 0), ("switch", 100)):
            target = first if phase == "initial" else second
            for k in STEPS:
                learner = make_learner(name, **options)
                for _ in range(warmup):
                    learner.update("g", priors, draw(first))
                for _ in range(k):
                    learner.update("g", priors, draw(target))
                probs = learner.probabilities("g")
                counts = [interactions(probs, draw(target), rng) for _ in range(10)]
                table.setdefault((phase, k), []).extend(counts)
    return {key: statistics.mean(v) for key, v in table.items()}


@pytest.fixture(scope="module")
def results():
    out = {label: simulate(*spec) for label, spec in LEARNERS.items()}
    print("\nmean interactions (1200 test records per cell)")
    print("learner            " + " ".join(f"{p[:4]}{k:>3}" for p in ("initial", "switch")
                                           for k in STEPS))
    for label, r in out.items():
        print(f"{label:18s} " + " ".join(f"{r[(p, k)]:7.3f}" for p in ("initial", "switch")
                                         for k in STEPS))
    return out


def test_the_mixture_and_the_changepoint_learner_follow_a_change_of_habit_faster(results):
    eq2 = results["eq2"]
    for label in ("dirichlet-mix", "changepoint"):
        for k in (5, 15):
            assert results[label][("switch", k)] < eq2[("switch", k)] - 0.15, (label, k)


def test_the_better_learners_are_no_worse_than_eq2_on_stable_habits(results):
    eq2 = results["eq2"]
    for label in ("dirichlet", "dirichlet-mix", "changepoint"):
        for k in STEPS:
            # 1200 records: the standard error of a mean is about 0.03
            assert results[label][("initial", k)] <= eq2[("initial", k)] + 0.06


def test_eq2_weights_matter_recent_first_switches_faster(results):
    assert results["eq2"][("switch", 50)] < results["eq2 oldest-first"][("switch", 50)] - 0.2
