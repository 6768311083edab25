"""`--mode task` and `--mode action` candidates from engine marginals."""
import random

import pytest

from intent.engine import Engine, Marginals
from intent.reasoning import action, task
from intent.rulebase import RuleBase


@pytest.fixture(scope="module")
def engine():
    return Engine(RuleBase.load())


def test_tasks_of_the_focus_group_best_first(engine):
    scene = engine.scene({"objects": [{"name": "knife"}, {"name": "table"}]})
    ranked = task.rank(scene, engine.evaluate(scene, {(("knife", "table"), "use"): 0.95}))
    assert [c["task"] for c in ranked] == ["use", "place"]
    assert ranked[0] == {"rank": 1, "task": "use", "objects": ["knife", "table"], "p": 0.95}


def test_exact_ties_are_broken_by_the_rng_uniformly():
    scene = type("S", (), {"group": ("x",)})()
    m = Marginals({(("x",), t): 0.5 for t in "abcd"}, {})
    firsts = [task.rank(scene, m, rng=random.Random(seed))[0]["task"] for seed in range(400)]
    counts = {t: firsts.count(t) for t in "abcd"}
    assert all(60 < n < 140 for n in counts.values()), counts
    assert [c["task"] for c in task.rank(scene, m)] == list("abcd")   # no rng: file order


def test_action_candidates_of_one_object(engine):
    scene = engine.scene({"objects": [{"name": "knife"}]})
    ranked = action.rank(scene, engine.evaluate(scene))
    assert len(ranked) == 5
    assert ranked[0]["p"] == pytest.approx(0.95)
    assert {(c["steps"][0]["action"], c["steps"][0]["part"]) for c in ranked[:2]} == {
        ("cutWith", "cuttingPart"), ("grasp", "holdingPart")}
    assert ranked[-1]["steps"] == [{"action": "push", "object": "knife",
                                    "part": "cuttingPart", "target": None}]


def test_action_candidates_of_a_pair_are_tuples_scored_by_the_product(engine):
    scene = engine.scene({"objects": [{"name": "bottle"}, {"name": "mug"}]})
    m = engine.evaluate(scene)
    ranked = action.rank(scene, m)
    assert len(ranked) == 6 * 6
    best = ranked[0]
    assert [s["object"] for s in best["steps"]] == ["bottle", "mug"]
    assert best["p"] == pytest.approx(0.95 * 0.95)
    ps = [c["p"] for c in ranked]
    assert ps == sorted(ps, reverse=True)
