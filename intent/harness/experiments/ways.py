"""How fast each evidence policy learns *which way* a user wants a task done.

The stock rule base has one fusion rule per task of a group (SPEC §4), so its experiments
never ask it. A rule base of one's own may give a task several ways (``intent lint
--alternatives``; ``logic/README.md``): passing a knife by its blade or by its handle. This
experiment takes every task of the simulated subjects' groups (:mod:`.subjects`) that has
more than one way in the rule base, and for each of its ways, a simulated user who wants the
task done that way (*the user's way*) — always, or with probability ``consistency`` at each
of the task's answers and else by one of the task's other ways, drawn evenly:

* the user answers ``answers`` times for that task, each answer followed by ``between``
  answers for the group's other tasks, drawn from the first subject's distribution over them
  (so that, as in life, the other tasks' yes answers name the same parts: the cuts between
  the passes grasp the knife's handle);
* every answer is one round of the confirmation loop (SPEC §6.2): the user refuses each
  proposal until the one they want, then accepts it; the task's answers teach the way
  (:mod:`intent.preferences`, ``docs/ds.md``);
* the same draws for every policy and every consistency (the other tasks from
  ``random.Random(seed)``, the ways from a generator of their own), each run on a fresh
  Reasoner with no profile, seeded by ``seed`` for its tie-breaking.

Reported per (group, task, way, policy): the interactions of each of the task's answers and
their mean; the interactions of each of the other tasks' answers (``between_interactions``,
in the order answered), and the mean of every answer (``mean_every``: what the user lives —
a way kept on top of the group costs the other tasks' answers); how many of the task's
answers wanted the user's way; and
``lead_after`` — the number of the task's answers after which the user's way is proposed
before every other way of the task and stays so (0: it led from the start; None: not within
the run).
"""
from __future__ import annotations

import random
from typing import Sequence

from intent.errors import IntentError
from intent.harness.experiments import subjects as simulated
from intent.harness.experiments.records import format_group

ANSWERS = 12          # answers for the task with ways, per run
BETWEEN = 1           # answers for the group's other tasks after each of them
CONSISTENCY = 1.0     # the probability that an answer for the task wants the user's way


def scene_of(group: Sequence[str]) -> dict:
    """The group's objects, seen for certain, with their default parts (SPEC §8)."""
    return {"objects": [{"name": name, "confidence": 1.0} for name in group]}


def ways_of(reasoner, group: Sequence[str]) -> dict[str, list[str]]:
    """``{task: [rule, ...]}`` of the group's tasks that have more than one way, each task's
    rules in the order a new user is proposed them."""
    by_task: dict[str, list[str]] = {}
    for candidate in reasoner.rank(scene_of(group)):
        by_task.setdefault(candidate["task"], []).append(candidate["rule"])
    return {task: rules for task, rules in by_task.items() if len(rules) > 1}


def answer(reasoner, scene: dict, wanted) -> int:
    """One round: the user refuses every proposal until ``wanted(candidate)`` and accepts it.
    Returns its number of interactions."""
    ranked = reasoner.rank(scene)
    at = next((k for k, c in enumerate(ranked) if wanted(c)), None)
    if at is None:
        raise IntentError("ways: the wanted candidate is not among the proposals")
    reasoner.feedback(scene, ranked[at], refused=ranked[:at])
    return at + 1


def run_way(logic, group: Sequence[str], task: str, way: str, policy: str, *, seed: int,
            answers: int = ANSWERS, between: int = BETWEEN,
            consistency: float = CONSISTENCY, ways: Sequence[str] = ()) -> dict:
    """One simulated user who wants ``task`` done by rule ``way``, under ``policy``: at each
    of the task's answers by ``way`` with probability ``consistency``, else by one of the
    task's other ``ways``."""
    from intent.reasoner import Reasoner

    reasoner = Reasoner(logic, seed=seed, policy=policy)
    scene = scene_of(group)
    others = _other_tasks(reasoner, group, task)
    other_ways = [w for w in ways if w != way]
    draws = random.Random(seed)
    way_draws = random.Random(f"{seed}:ways")
    leads = [_first_way(reasoner, scene, task) == way]      # before any answer
    counts, between_counts, wanted_way = [], [], 0
    for _ in range(answers):
        wanted = way
        if other_ways and way_draws.random() >= consistency:
            wanted = way_draws.choice(other_ways)
        wanted_way += wanted == way
        counts.append(answer(reasoner, scene,
                             lambda c, w=wanted: c["task"] == task and c["rule"] == w))
        for _ in range(between if others else 0):
            other = draws.choices(list(others), weights=list(others.values()))[0]
            between_counts.append(answer(reasoner, scene, lambda c, t=other: c["task"] == t))
        leads.append(_first_way(reasoner, scene, task) == way)
    return {"group": format_group(tuple(group)), "task": task, "way": way, "policy": policy,
            "interactions": counts, "mean": sum(counts) / len(counts),
            "between_interactions": between_counts,
            "mean_every": (sum(counts) + sum(between_counts))
            / (len(counts) + len(between_counts)),
            "wanted_way": wanted_way, "lead_after": lead_after(leads)}


def lead_after(leads: Sequence[bool]) -> int | None:
    """``leads[j]``: whether the way led after j answers. The first j from which it leads to
    the end (0: from the start), None if it does not lead at the end."""
    if not leads or not leads[-1]:
        return None
    j = len(leads)
    while j > 0 and leads[j - 1]:
        j -= 1
    return j


def run_ways(logic=None, *, seed: int = 0, answers: int = ANSWERS, between: int = BETWEEN,
             consistency: float = CONSISTENCY, policies: Sequence[str] | None = None,
             seeds: int = 1) -> dict:
    """Every way of every task with several ways, under every policy (module docstring), on
    ``seeds`` seeds from ``seed``: the rows of every seed (each with its ``seed``) and, per
    (group, task, way, policy), their ``means``."""
    from intent.reasoner import Reasoner
    from intent.reasoning.policy import MODES

    if answers < 1 or between < 0 or seeds < 1:
        raise IntentError(f"ways: answers {answers} and seeds {seeds} must be at least 1, "
                          f"between {between} at least 0")
    if not 0.0 <= consistency <= 1.0:      # also refuses NaN
        raise IntentError(f"ways: consistency {consistency} must be in [0, 1]")
    policies = tuple(policies or MODES)
    probe = Reasoner(logic, seed=seed)
    known = set(probe.rulebase.objects)
    runs: list[tuple] = []
    for group in simulated.GROUPS:
        if not set(group) <= known:
            continue
        for task, rules in ways_of(probe, group).items():
            runs += [(group, task, rule, policy, rules) for rule in rules
                     for policy in policies]
    rows = [{"seed": k, **run_way(logic, group, task, rule, policy, seed=k, answers=answers,
                                  between=between, consistency=consistency, ways=rules)}
            for k in range(seed, seed + seeds) for group, task, rule, policy, rules in runs]
    return {"seed": seed, "seeds": seeds, "answers": answers, "between": between,
            "consistency": consistency, "policies": list(policies), "rows": rows,
            "means": means(rows)}


def means(rows: Sequence[dict]) -> list[dict]:
    """Per (group, task, way, policy), in the rows' order: the seeds' mean interactions per
    answer of the task (``mean``) and per answer of every task (``mean_every``), the mean
    number of the task's answers that wanted the user's way (``wanted_way``), and on how
    many seeds the user's way led at the end (``led``) of how many (``seeds``)."""
    by: dict[tuple, list[dict]] = {}
    for r in rows:
        by.setdefault((r["group"], r["task"], r["way"], r["policy"]), []).append(r)
    out = []
    for (group, task, way, policy), runs in by.items():
        n = len(runs)
        out.append({"group": group, "task": task, "way": way, "policy": policy, "seeds": n,
                    "mean": sum(r["mean"] for r in runs) / n,
                    "mean_every": sum(r["mean_every"] for r in runs) / n,
                    "wanted_way": sum(r["wanted_way"] for r in runs) / n,
                    "answers": len(runs[0]["interactions"]),
                    "led": sum(r["lead_after"] is not None for r in runs)})
    return out


def table(result: dict) -> str:
    """The result as a Markdown table (``ways.md``): each run's row for one seed, the means
    over the seeds for several."""
    consistency = result["consistency"]
    wants = ("" if consistency == 1
             else f", the user's way wanted at each with p = {consistency:g}")
    seeds = result["seeds"]
    which = (f"seed {result['seed']}" if seeds == 1
             else f"seeds {result['seed']}–{result['seed'] + seeds - 1}, means")
    lines = [f"# Learning the user's way of a task ({result['answers']} answers for the "
             f"task, {result['between']} for the group's other tasks after each{wants}; "
             f"{which})", ""]
    if not result["rows"]:
        return "\n".join(lines + [NO_WAYS, ""])
    lines += [f"| group | task | the user's way | policy | wanted | "
              f"{'leads after' if seeds == 1 else 'leads at the end'} | "
              "mean interactions (the task) | (every answer) |",
              "|---|---|---|---|---|---|---|---|"]
    if seeds == 1:
        cells = [(f"{r['wanted_way']} of {len(r['interactions'])}",
                  "never" if r["lead_after"] is None else f"{r['lead_after']} answers", r)
                 for r in result["rows"]]
    else:
        cells = [(f"{m['wanted_way']:.1f} of {m['answers']}",
                  f"{m['led']} of {m['seeds']} seeds", m) for m in result["means"]]
    for wanted, lead, r in cells:
        lines.append(f"| {r['group']} | {r['task']} | {r['way']} | {r['policy']} | "
                     f"{wanted} | {lead} | {r['mean']:.2f} | {r['mean_every']:.2f} |")
    return "\n".join(lines + [""])


NO_WAYS = ("No task of the simulated subjects' groups has more than one way in this rule "
           "base (the stock rule base has one per task, SPEC §4).")


def _other_tasks(reasoner, group, task) -> dict[str, float]:
    """The group's other tasks (those of its candidates) weighted by the first subject's
    probabilities of them (equal weights for a group the subjects do not define)."""
    tasks = [t for t in dict.fromkeys(c["task"] for c in reasoner.rank(scene_of(group)))
             if t != task]
    defined = simulated.SUBJECTS[0].distributions.get(tuple(group), {})
    weights = {t: defined.get(t, 0.0) for t in tasks}
    if not any(weights.values()):
        weights = {t: 1.0 for t in tasks}
    return {t: w for t, w in weights.items() if w > 0}


def _first_way(reasoner, scene, task) -> str:
    return next(c["rule"] for c in reasoner.rank(scene) if c["task"] == task)


__all__ = ["ANSWERS", "BETWEEN", "CONSISTENCY", "NO_WAYS", "scene_of", "ways_of", "answer",
           "run_way", "lead_after", "run_ways", "means", "table"]
