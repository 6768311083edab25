"""The end-to-end demo (``intent demo``): laser, perception, proposals, the user, the Jaco.

The full chain needs the shipped perception weights; the joining logic (who accepts what,
how a broken link is reported) is also tested with the perception stage replaced, which
needs no weights and runs no arm.
"""
import io
import json
import subprocess
import sys

import pytest

from intent.harness import demo as D
from perception.predictor import DEFAULT_WEIGHTS

SPEC_DEMO_KEYS = {"success", "scene", "candidates", "accepted", "execution", "images"}
needs_weights = pytest.mark.skipif(not (DEFAULT_WEIGHTS / "model.json").is_file(),
                                   reason="no shipped perception weights (intent train-perception)")


@needs_weights
def test_default_demo_runs_the_whole_chain(tmp_path):
    summary = D.run_demo(D.DemoConfig(out=tmp_path))
    assert SPEC_DEMO_KEYS <= set(summary)
    scenario = D.SCENARIOS[D.DEFAULT_SCENARIO]
    # the laser-pointed objects are the scene's objects, in the order they were pointed at
    assert [o["name"] for o in summary["scene"]["objects"]] == list(scenario.attend)
    assert all(0.0 <= o["confidence"] <= 1.0 for o in summary["scene"]["objects"])
    # the simulated user accepted its wish, after refusing every proposal ranked above it
    acc = summary["accepted"]
    assert acc is not None and acc["task"] == scenario.intent
    assert summary["user"]["proposals"] == acc["rank"]
    assert [a["answer"] for a in summary["user"]["answers"]] == ["n"] * (acc["rank"] - 1) + ["y"]
    # one result per executed step, in the sequence's order, each with its reason
    ex = summary["execution"]
    assert [r["action"] for r in ex][:len(acc["steps"])] == [s["action"] for s in acc["steps"]]
    assert all(isinstance(r["success"], bool) and r["reason"] for r in ex)
    assert summary["success"] is True and summary["failure"] is None
    assert all(r["success"] for r in ex)
    for image in summary["images"]:
        assert (tmp_path / image.split(str(tmp_path) + "/")[-1]).stat().st_size > 1000
    assert (tmp_path / "demo_strip.png").is_file()
    from PIL import Image
    with Image.open(tmp_path / "demo.gif") as gif:   # the laser frames, then the arm
        assert gif.n_frames > summary["perception"]["frames"]
    assert json.loads((tmp_path / "summary.json").read_text())["success"] is True


@needs_weights
def test_demo_json_is_exactly_the_spec_shape(tmp_path):
    out = subprocess.run([sys.executable, "-m", "intent", "demo", "--json", "--no-video",
                          "--out", str(tmp_path / "d")],
                         capture_output=True, text=True, timeout=300)
    summary = json.loads(out.stdout)
    assert set(summary) == SPEC_DEMO_KEYS
    assert out.returncode == (0 if summary["success"] else 1), out.stderr
    assert summary["execution"] and summary["accepted"] is not None
    for r in summary["execution"]:
        assert set(r) == {"action", "success", "reason"}
    assert summary["images"] and all(p.startswith(str(tmp_path / "d")) for p in summary["images"])


def test_the_simulated_user_accepts_only_its_wish_on_what_it_pointed_at():
    from intent.reasoner import Reasoner
    ranked = Reasoner().rank({"objects": [{"name": "bottle"}, {"name": "mug"}]})
    tasks = [c["task"] for c in ranked]
    wish = tasks[-1]
    accepted, answers = D.simulated_answers(ranked, ("bottle", "mug"), wish)
    assert accepted is ranked[-1]
    assert [a["answer"] for a in answers] == ["n"] * (len(ranked) - 1) + ["y"]
    # the same wish for objects it did not point at (the other order): refused throughout
    accepted, answers = D.simulated_answers(ranked, ("mug", "bottle"), wish)
    assert accepted is None and [a["answer"] for a in answers] == ["n"] * len(ranked)


def _perceived(names):
    """A perception stage that 'saw' ``names`` (the real one needs the weights)."""
    def perceive(world, scenario, attempt=0, refused=()):
        scene = {"objects": [{"name": n, "confidence": 0.9} for n in names]}
        return D.Perception(scene, [], [], {}, 0.0)
    return perceive


def test_a_perception_mistake_is_reported_and_nothing_runs():
    scenario = D.SCENARIOS[D.DEFAULT_SCENARIO]
    summary = D.run_demo(D.DemoConfig(perception=_perceived(scenario.attend[::-1])))
    assert summary["success"] is False and summary["accepted"] is None
    assert summary["execution"] == [] and summary["perception"]["ok"] is False
    assert "perception selected" in summary["failure"]
    assert summary["user"]["proposals"] == len(summary["candidates"]) > 0
    text = D.describe(summary)      # the account printed without --json says so too
    assert "NOT what the user pointed at" in text
    assert text.splitlines()[-1].startswith("success: False — perception selected")


def test_the_user_points_again_when_the_robot_shows_other_objects():
    """Wrong objects, then nothing, then the right one: three pointings, each recorded, the
    object the user refused ruled out of the pointings after it; with one attempt allowed
    the first mistake ends the run."""
    seen = iter([("cup",), (), ("mug",)])
    calls = []

    def perceive(world, scenario, attempt=0, refused=()):
        calls.append((attempt, refused))
        return _perceived(next(seen))(world, scenario)

    summary = D.run_demo(D.DemoConfig(attend=("mug",), intent="grasp", others=(),
                                      perception=perceive))
    assert calls == [(0, ()), (1, ("cup",)), (2, ("cup",))]
    assert summary["perception"]["attempts"] == [["cup"], [], ["mug"]]
    assert summary["perception"]["ok"] and summary["accepted"]["task"] == "grasp"
    assert "the robot showed cup; the user points again" in D.describe(summary)
    seen = iter([("cup",)])
    calls.clear()
    once = D.run_demo(D.DemoConfig(attend=("mug",), intent="grasp", others=(), attempts=1,
                                   perception=perceive))
    assert calls == [(0, ())] and once["perception"]["attempts"] == [["cup"]]
    assert once["success"] is False and once["failure"].startswith("perception selected cup")


def test_nothing_selected_is_a_failure_not_an_error():
    summary = D.run_demo(D.DemoConfig(perception=_perceived(())))
    assert summary["success"] is False and summary["candidates"] == []
    assert summary["failure"] == "perception selected no object"


def test_interactive_refusals_are_counted():
    scenario = D.SCENARIOS[D.DEFAULT_SCENARIO]
    said = []
    summary = D.run_demo(D.DemoConfig(interactive=True, answers=io.StringIO("n\n" * 20),
                                      say=said.append, perception=_perceived(scenario.attend)))
    n = len(summary["candidates"])
    assert n > 0 and summary["user"]["proposals"] == n and summary["accepted"] is None
    assert summary["success"] is False and summary["execution"] == []
    assert sum("accept? [y/n]" in line for line in said) == n


@pytest.mark.parametrize("args, named", [
    (["--objects", "spaceship"], "spaceship"),
    (["--objects", "bottle+mug", "--intent", "fly"], "fly"),
    (["--objects", "bottle+mug", "--others", "mug"], "mug"),
    (["--objects", "knife+table+mug"], "knife+table+mug"),
])
def test_bad_options_are_one_line_errors(tmp_path, args, named):
    out = subprocess.run([sys.executable, "-m", "intent", "demo", *args,
                          "--out", str(tmp_path / "d")], capture_output=True, text=True,
                         timeout=120)
    assert out.returncode == 2, out.stdout
    assert out.stderr.startswith("intent: error:") and out.stderr.count("\n") == 1
    assert named in out.stderr


def _seeing_what_is_pointed_at(world, scenario, attempt=0, refused=()):
    """A perception stage that sees exactly the objects pointed at, with default parts."""
    return D.Perception({"objects": [{"name": n, "confidence": 0.9} for n in scenario.attend]},
                        [], [], {}, 0.0)


def test_a_yes_that_needs_a_second_object_asks_for_it_and_goes_on_with_the_pair():
    # pourIn on a single mug: pour into it from what? The robot asks, the user points at a
    # container on the table (staged when --others has none), the pair's sequence runs.
    said = []
    summary = D.run_demo(D.DemoConfig(attend=("mug",), intent="pourIn", others=(),
                                      perception=_seeing_what_is_pointed_at, say=said.append))
    second = summary["second_object"]
    assert second["request"] == ("To pourIn the mug I need a container to pour from: please "
                                 "point the laser at it.")
    source = second["pointed_at"]
    assert source in summary["world"]["objects"] and second["attempts"] == [[source]]
    assert second["single"]["task"] == "pourIn" and second["single"]["objects"] == ["mug"]
    acc = summary["accepted"]
    assert acc["task"] == "pourIn" and acc["objects"] == ["mug", source]
    # the container poured from holds the liquid, is grasped and poured into the mug
    assert summary["world"]["liquid"] == {source: 12}
    assert [s["object"] for s in acc["steps"]] == [source, source]
    assert summary["execution"][0]["action"] == "grasp"
    assert said == []                        # the simulated user's run prints nothing itself
    assert "the robot asks: To pourIn the mug" in D.describe(summary)


def test_a_second_object_on_the_table_is_the_one_pointed_at():
    summary = D.run_demo(D.DemoConfig(attend=("chair",), intent="place", others=("switch", "knife"),
                                      perception=_seeing_what_is_pointed_at))
    assert summary["second_object"]["pointed_at"] == "knife"
    assert summary["world"]["objects"] == ["chair", "switch", "knife"]
    assert summary["accepted"]["objects"] == ["knife", "chair"]


def test_pointing_at_a_default_distractor_draws_another():
    scenario = D.SCENARIOS[D.DEFAULT_SCENARIO]
    pointed = scenario.others[0]
    summary = D.run_demo(D.DemoConfig(attend=(pointed,), intent="grasp",
                                      perception=_seeing_what_is_pointed_at))
    objects = summary["world"]["objects"]
    assert objects[0] == pointed and objects.count(pointed) == 1
    assert len(objects) == 1 + len(scenario.others)
    assert summary["accepted"]["task"] == "grasp"


def test_an_object_seen_without_parts_ends_the_run_cleanly():
    # Perception may find an object but none of its parts ("parts": {}); whatever the
    # engine makes of that, the demo reports a failed run instead of stopping with an error.
    def perceive(world, scenario, attempt=0, refused=()):
        return D.Perception({"objects": [{"name": "switch", "confidence": 0.4, "parts": {}}]},
                            [], [], {}, 0.0)
    summary = D.run_demo(D.DemoConfig(perception=perceive))
    assert summary["success"] is False and summary["execution"] == []
    assert summary["failure"].startswith("perception selected switch")


def test_a_profile_keeps_what_the_yes_taught(tmp_path):
    profile = tmp_path / "user.json"
    config = D.DemoConfig(attend=("mug",), intent="pourIn", others=(), profile=profile,
                          perception=_perceived(("mug",)))
    first = D.run_demo(config)["user"]["learned"]
    assert first["task"] == "pourIn" and profile.is_file()
    second = D.run_demo(config)["user"]["learned"]
    assert second["before"] == first["after"]
    assert second["after"]["pourIn"] > first["after"]["pourIn"]
