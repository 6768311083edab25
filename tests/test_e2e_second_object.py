"""A single-object yes that needs a second object: what logic/second_object.pl says, the
robot's sentence, the completed pair, and `intent lint`'s check of the facts."""
import shutil

import pytest

from intent.harness import chain
from intent.harness import second_object as SO
from intent.harness.cli import main
from intent.reasoner import Reasoner


@pytest.fixture(scope="module")
def reasoner():
    return Reasoner()


def candidate(reasoner, objects, task):
    return chain.expected_candidate(reasoner, objects, task)


def test_which_yes_needs_a_second_object(reasoner):
    rb = reasoner.rulebase
    need = chain.second_object_needed(rb, candidate(reasoner, ("mug",), "pourIn"))
    assert need.request() == ("To pourIn the mug I need a container to pour from: please "
                              "point the laser at it.")
    assert need.pair("bottle") == ("mug", "bottle")              # pointed first
    chair = chain.second_object_needed(rb, candidate(reasoner, ("chair",), "place"))
    assert chair.pair("knife") == ("knife", "chair")             # the new object first
    assert chair.fits(rb, "knife") and not chair.fits(rb, "table") and not chair.fits(rb, "chair")
    # a graspable object placed alone goes to the free place; a pair needs nothing more
    assert chain.second_object_needed(rb, candidate(reasoner, ("mug",), "place")) is None
    assert chain.second_object_needed(rb, candidate(reasoner, ("knife",), "use")) is None
    assert chain.second_object_needed(rb, candidate(reasoner, ("bottle", "mug"), "pourOut")) is None


def test_the_completed_pair_is_the_pair_task_on_what_was_seen(reasoner):
    need = chain.second_object_needed(reasoner.rulebase, candidate(reasoner, ("mug",), "pourIn"))
    first = {"name": "mug", "confidence": 0.8}
    second = {"name": "bottle", "confidence": 0.7}
    scene, cand = chain.complete(reasoner, need, first, second)
    assert [o["name"] for o in scene["objects"]] == ["mug", "bottle"]
    full = candidate(reasoner, ("mug", "bottle"), "pourIn")
    assert {k: cand[k] for k in ("rule", "task", "objects", "steps")} == {
        k: full[k] for k in ("rule", "task", "objects", "steps")}
    assert cand["bel"] < full["bel"]     # what was seen, less sure than certainty
    # the bottle poured from: grasped, then poured into the mug
    assert [(s["action"], s["object"]) for s in cand["steps"]] == [("grasp", "bottle"),
                                                                   ("pourWith", "bottle")]
    assert chain.liquid_for(reasoner.rulebase, cand["steps"]) == {"bottle": chain.LIQUID_DROPS}
    # the second pointing saw the bottle without its containingPart: no pair candidate
    _, none = chain.complete(reasoner, need, first, dict(second, parts={"holdingPart": 0.9}))
    assert none is None


def test_the_second_pointing_rules_out_what_cannot_fill_the_role(reasoner):
    rb = reasoner.rulebase
    need = chain.second_object_needed(rb, candidate(reasoner, ("mug",), "insertIn"))
    names = ["mug", "knife", "cup", "toothbrush", "table"]
    out = SO.unfitting(rb, need, names)
    assert out == [o for o in names if not need.fits(rb, o)]
    assert "mug" in out and "knife" not in out and "toothbrush" not in out
    # chain.point gives the perception those names from the first pointing on, and adds
    # what the user refuses after each pointing
    asked, readings = [], iter([("cup",), ("knife",)])

    def perceive(attempt, refused):
        asked.append(refused)
        return chain.Perception({"objects": [{"name": n} for n in next(readings)]},
                                [], [], {}, 0.0)
    seen, shown = chain.point(perceive, ("knife",), 3, ruled_out=("mug", "table", "mug"))
    assert asked == [("mug", "table"), ("mug", "table", "cup")]
    assert shown == [("cup",), ("knife",)] and seen.selected == ("knife",)


def test_no_liquid_without_a_pour(reasoner):
    steps = candidate(reasoner, ("knife", "table"), "place")["steps"]
    assert chain.liquid_for(reasoner.rulebase, steps) == {}


@pytest.fixture
def logic_copy(tmp_path, logic_dir):
    copy = tmp_path / "logic"
    shutil.copytree(logic_dir, copy)
    return copy


def lint(directory, capsys):
    code = main(["lint", "--logic", str(directory)])
    return code, capsys.readouterr().out


def test_the_stock_facts_pass_lint(logic_dir, capsys):
    assert SO.problems(Reasoner(logic_dir).rulebase) == []
    code, out = lint(logic_dir, capsys)
    assert code == 0, out


@pytest.mark.parametrize("old, new, message", [
    ("second_object(pourIn, refillable, source, container,",
     "second_object(pourIn, refillable, source, spaceship,", "unknown class 'spaceship'"),
    ("pointed_first, pourIn).", "upside_down, pourIn).", "order 'upside_down'"),
    ("second_object(place, furniture, load,", "second_object(place, furniture, cargo,",
     "role 'cargo' has no role_phrase"),
    # pushing furniture with a second object: no pair task push exists for any pair
    ("second_object(place, furniture, load, graspable, second_first, place).",
     "second_object(place, furniture, load, graspable, second_first, push).",
     "completes place as push"),
])
def test_a_bad_fact_is_reported_with_file_and_line(logic_copy, capsys, old, new, message):
    path = logic_copy / "second_object.pl"
    text = path.read_text()
    assert old in text
    path.write_text(text.replace(old, new, 1))
    line = next(i for i, l in enumerate(path.read_text().splitlines(), start=1) if new in l)
    code, out = lint(logic_copy, capsys)
    assert code == 1
    assert f"second_object.pl:{line}: second_object/6: " in out and message in out, out
