"""`intent e2e-eval` end to end on a small setting: one row of every kind through the whole
chain, and the command with the real shipped perception on one row.

Where the networks are not the thing under test, the perception stage that sees exactly the
objects pointed at (``chain.true_perception``, ``--true-perception``) stands in for them; the world, the
reasoning, the simulated user, the second pointing and the arm are the real ones.
"""
import json
import subprocess
import sys

import pytest

from intent.harness import chain
from intent.harness.e2e import Setting, evaluate
from intent.harness.e2e.report import markdown
from intent.harness.e2e.rows import check_row
from intent.reasoner import Reasoner
from perception.predictor import DEFAULT_WEIGHTS

needs_weights = pytest.mark.skipif(not (DEFAULT_WEIGHTS / "model.json").is_file(),
                                   reason="no shipped perception weights")


@pytest.mark.slow
def test_one_row_of_every_kind_runs_through_the_chain():
    from robot.world import available_objects
    reasoner = Reasoner()
    rb, catalogue = reasoner.rulebase, available_objects()
    rows = [check_row(objects, task, rb, catalogue, reasoner, "test") for objects, task in (
        (("remote",), "grasp"), (("knife", "table"), "place"), (("chair",), "place"),
        (("bottle",), "insertIn"))]
    assert [r.kind for r in rows] == ["single", "pair", "second", "cannot"]
    setting = Setting(trials=1, seed=5, perception=chain.true_perception)
    report = evaluate(rows, setting, rb, catalogue, progress=False)
    by_key = {r["key"]: r for r in report["rows"]}
    for row in rows[:3]:
        (record,) = report["records"][row.key]
        # the simulated user said yes to its wish; the rule base's sequence ran on the arm
        assert record["accepted"]["task"] == row.task
        assert record["right_part"] is True
        assert record["execution"], record
        assert record["success"], record["reason"]
        assert by_key[row.key]["success_rate"] == 1.0 and by_key[row.key]["right_part"] == 1
    second = report["records"]["chair:place"][0]
    assert second["request"].startswith("To place the chair I need a graspable")
    assert second["pointings"] == 2 and second["second"] in second["others"] + [second["second"]]
    assert second["accepted"]["completed"]["objects"] == [second["second"], "chair"]
    # the row the arm cannot do is listed with its reason, not run
    assert by_key["bottle:insertIn"]["trials"] == 0 and by_key["bottle:insertIn"]["reason"]
    assert report["totals"]["trials"] == 3 and report["totals"]["rows_cannot"] == 1
    table = markdown(report)
    assert "| remote grasp | single | 1/1 |" in table and "bottle insertIn:" in table


@needs_weights
@pytest.mark.slow
def test_the_command_runs_the_shipped_perception_on_a_row(tmp_path):
    rows = tmp_path / "rows.csv"
    rows.write_text("objects,task\nbottle+mug,pourOut\n")
    out = subprocess.run([sys.executable, "-m", "intent", "e2e-eval", "--trials", "1",
                          "--seed", "2", "--rows", str(rows), "--json", "--no-progress",
                          "--out", str(tmp_path / "out")],
                         capture_output=True, text=True, timeout=600)
    assert out.returncode == 0, out.stderr
    report = json.loads(out.stdout)
    (row,) = report["rows"]
    assert row["key"] == "bottle+mug:pourOut" and row["trials"] == 1 and row["seeds"] == [2]
    assert row["successes"] + sum(row["failures"].values()) == 1
    assert report["totals"]["trials"] == 1
    for name in ("e2e.json", "e2e.md", "e2e.png", "trials.jsonl"):
        assert (tmp_path / "out" / name).stat().st_size > 100
    (record,) = [json.loads(line) for line in (tmp_path / "out" / "trials.jsonl").open()]
    # the real perception saw frames: the pointings and what they selected are recorded
    assert record["pointings"] >= 1 and record["timing_s"]["perception_s"] > 0


def perceived_trial(objects, task, seed):
    """The record of one e2e trial of the row, seed ``seed``, perception only (no arm)."""
    from robot.world import available_objects
    reasoner = Reasoner()
    rb, catalogue = reasoner.rulebase, available_objects()
    row = check_row(objects, task, rb, catalogue, reasoner, "test")
    report = evaluate([row], Setting(trials=1, seed=seed, execute=False), rb, catalogue,
                      progress=False)
    (record,) = report["records"][row.key]
    return record


@needs_weights
def test_the_scoop_beside_the_switch_plate_is_selected_where_the_user_points():
    # e2e trial 7208 of scoop grasp: a dim spot on the small blue scoop, the switch plate's
    # bright corner beside it. A verifier trained on random views only took the corner for
    # the spot at all three pointings (the switch, then nothing twice).
    record = perceived_trial(("scoop",), "grasp", 7208)
    assert "switch" in record["others"]
    assert record["shown"] == [[["scoop"]]], record["shown"]
    assert record["success"], record["reason"]


@needs_weights
def test_the_second_pointing_finds_a_thin_tool_behind_a_cup():
    # e2e trial 7905 of mug insertIn: the toothbrush lies behind the cup, and the spot on
    # its few visible pixels was read as the mug, the cup and the table by turns (nothing,
    # nothing, then the mug). Asked for a tool to insert, the robot rules out whatever is
    # none, and the toothbrush is selected.
    record = perceived_trial(("mug",), "insertIn", 7905)
    assert record["second"] == "toothbrush" and "cup" in record["others"]
    assert record["shown"][1][-1] == ["toothbrush"], record["shown"]
    assert record["success"], record["reason"]


def test_bad_options_are_one_line_errors(tmp_path):
    for args, named in ((["--trials", "0"], "--trials 0"),
                        (["--rows", str(tmp_path / "none.csv")], "none.csv"),
                        (["--only", "spaceship"], "spaceship")):
        out = subprocess.run([sys.executable, "-m", "intent", "e2e-eval", *args,
                              "--out", str(tmp_path / "o")], capture_output=True, text=True,
                             timeout=300)
        assert out.returncode == 2 and out.stderr.startswith("intent: error:"), out.stderr
        assert out.stderr.count("\n") == 1 and named in out.stderr


@pytest.mark.slow
def test_true_perception_runs_the_reasoning_and_the_arm_alone(tmp_path):
    out = subprocess.run([sys.executable, "-m", "intent", "e2e-eval", "--trials", "1",
                          "--seed", "3", "--only", "remote:press", "--true-perception",
                          "--json", "--no-progress", "--out", str(tmp_path / "out")],
                         capture_output=True, text=True, timeout=600)
    assert out.returncode == 0, out.stderr
    report = json.loads(out.stdout)
    assert report["true_perception"] is True
    (row,) = report["rows"]
    assert row["key"] == "remote:press" and row["successes"] == 1, row
    (record,) = [json.loads(line) for line in (tmp_path / "out" / "trials.jsonl").open()]
    assert record["selected"] == ["remote"] and record["timing_s"]["perception_s"] < 0.01
    assert "--true-perception" in (tmp_path / "out" / "e2e.md").read_text().splitlines()[0]
