"""``intent experiment ways``: how fast each evidence policy learns the way a user wants a
task done, on a rule base that gives a task several ways (the copy with r90, passing the
knife by its handle, of tests/test_habits_preferences.py)."""
import json

import pytest

from intent.harness.cli import main
from intent.harness.experiments.ways import NO_WAYS, lead_after
from test_habits_preferences import two_ways_to_pass  # noqa: F401 (the fixture)


@pytest.fixture
def two_ways(two_ways_to_pass):  # noqa: F811
    return two_ways_to_pass


@pytest.mark.parametrize("leads, expected", [
    ([True, True, True], 0), ([False, False, True, True], 2), ([True, False, True], 2),
    ([True, False], None), ([False], None), ([False, True], 1)])
def test_lead_after_is_where_the_final_run_of_leads_starts(leads, expected):
    assert lead_after(leads) == expected


def test_each_policy_on_each_way_of_passing_the_knife(two_ways, tmp_path, capsys):
    out = tmp_path / "out"
    assert main(["experiment", "ways", "--logic", str(two_ways), "--out", str(out),
                 "--answers", "5", "--no-progress"]) == 0
    printed = capsys.readouterr().out
    result = json.loads((out / "ways.json").read_text())
    assert (result["answers"], result["between"], result["seed"]) == (5, 1, 0)
    rows = {(r["way"], r["policy"]): r for r in result["rows"]}
    policies = result["policies"]
    assert set(rows) == {(way, p) for way in ("r7", "r90") for p in policies}
    assert all(r["group"] == "knife" and r["task"] == "pass" for r in result["rows"])
    for r in result["rows"]:
        assert len(r["interactions"]) == 5 and min(r["interactions"]) >= 1
        assert r["mean"] == pytest.approx(sum(r["interactions"]) / 5)
        between = r["between_interactions"]               # one other task after each
        assert len(between) == 5 and min(between) >= 1
        assert r["mean_every"] == pytest.approx((sum(r["interactions"]) + sum(between)) / 10)
    # the handle way is the rule base's first (OA 0.95 against 0.3): it leads from the start
    assert all(rows["r90", p]["lead_after"] == 0 for p in policies)
    # the blade way: never under the paper's fusion, after 2 answers under the default
    # (the refusals are counted as the way of passing, tests/test_habits_preferences.py)
    assert rows["r7", "point"]["lead_after"] is None
    assert rows["r7", "frequencies"]["lead_after"] == 2
    assert rows["r7", "frequencies"]["mean"] < rows["r7", "point"]["mean"]
    # a way the user never takes falls below the knife's other tasks: fewer interactions over
    # every answer than the paper's fusion, which keeps both ways of passing on top
    for way in ("r7", "r90"):
        assert rows[way, "frequencies"]["mean_every"] < rows[way, "point"]["mean_every"]
    table = (out / "ways.md").read_text()
    assert "| knife | pass | r7 | frequencies | 5 of 5 | 2 answers |" in table
    assert "(the task) | (every answer) |" in table
    assert "| knife | pass | r7 | point | 5 of 5 | never |" in table
    assert (out / "fig17_ways.png").stat().st_size > 0
    assert "| knife | pass | r7 | frequencies | 5 of 5 | 2 answers |" in printed


def test_one_policy_and_the_stock_rule_base(two_ways, tmp_path, capsys):
    assert main(["experiment", "ways", "--logic", str(two_ways), "--policy", "point",
                 "--answers", "2", "--json", "--out", ""]) == 0
    result = json.loads(capsys.readouterr().out)
    assert result["policies"] == ["point"] and len(result["rows"]) == 2
    out = tmp_path / "stock"
    assert main(["experiment", "ways", "--out", str(out), "--answers", "2"]) == 0
    assert json.loads((out / "ways.json").read_text())["rows"] == []
    assert NO_WAYS in (out / "ways.md").read_text()
    assert not (out / "fig17_ways.png").exists()


def test_bad_settings_are_one_line(two_ways, capsys):
    assert main(["experiment", "ways", "--logic", str(two_ways), "--answers", "0",
                 "--out", ""]) != 0
    err = capsys.readouterr().err.strip()
    assert "--answers 0: must be at least 1" in err and "\n" not in err


def test_a_user_who_mixes_the_ways(two_ways, tmp_path):
    """--consistency P: each pass wants the user's way with probability P, else the other
    way, drawn from a generator of its own (the same for every policy); the learning policy
    ends with the usual way on top for both users, the paper's fusion never has the blade."""
    import random
    out = tmp_path / "mixed"
    assert main(["experiment", "ways", "--logic", str(two_ways), "--consistency", "0.8",
                 "--answers", "40", "--policy", "frequencies", "--out", str(out),
                 "--no-progress"]) == 0
    result = json.loads((out / "ways.json").read_text())
    assert result["consistency"] == 0.8
    draws, wanted = random.Random("0:ways"), 0
    for _ in range(40):
        if draws.random() < 0.8:
            wanted += 1
        else:
            draws.choice(["the other way"])    # the one other way: the same draw is used
    rows = {r["way"]: r for r in result["rows"]}
    assert {r["wanted_way"] for r in rows.values()} == {wanted}
    assert 20 < wanted < 40                       # the user did mix the ways
    for r in rows.values():
        assert r["lead_after"] is not None and r["lead_after"] <= 40
    table = (out / "ways.md").read_text()
    assert "p = 0.8" in table and f"| {wanted} of 40 |" in table
    # the paper's fusion on the same draws: the blade way never leads
    point = tmp_path / "point"
    assert main(["experiment", "ways", "--logic", str(two_ways), "--consistency", "0.8",
                 "--answers", "40", "--policy", "point", "--out", str(point),
                 "--no-progress"]) == 0
    point_rows = {r["way"]: r for r in json.loads((point / "ways.json").read_text())["rows"]}
    assert point_rows["r7"]["lead_after"] is None
    assert point_rows["r7"]["wanted_way"] == wanted
    assert rows["r7"]["mean"] < point_rows["r7"]["mean"]
    assert rows["r7"]["mean_every"] < point_rows["r7"]["mean_every"]
    # the usual way leads from the start for the handle-way user: the blade passes' answers
    # refuse the handle way only as often as they happen, whichever came first
    assert rows["r90"]["lead_after"] == 0


@pytest.mark.parametrize("value", ["1.5", "-0.1", "nan"])
def test_a_consistency_outside_0_1_is_one_line(two_ways, capsys, value):
    assert main(["experiment", "ways", "--logic", str(two_ways), "--consistency", value,
                 "--out", ""]) != 0
    err = capsys.readouterr().err.strip()
    assert f"--consistency {value}: must be in [0, 1]" in err and "\n" not in err


def test_the_figure_puts_each_answer_in_the_order_answered():
    from intent.harness.experiments.figures import _in_answer_order
    assert _in_answer_order([1, 2], [3, 4], 1) == [1, 3, 2, 4]
    assert _in_answer_order([1, 2], [3, 4, 5, 6], 2) == [1, 3, 4, 2, 5, 6]
    assert _in_answer_order([1, 2], [], 0) == [1, 2]


def test_several_seeds_report_their_means(two_ways, tmp_path, capsys):
    """--seeds N: the rows of seeds S .. S+N-1 (each with its seed, each as a run on that
    seed alone gives it) and, per way and policy, their means."""
    out = tmp_path / "seeds"
    assert main(["experiment", "ways", "--logic", str(two_ways), "--seeds", "3", "--seed", "5",
                 "--answers", "4", "--policy", "frequencies", "--out", str(out),
                 "--no-progress"]) == 0
    result = json.loads((out / "ways.json").read_text())
    assert result["seeds"] == 3 and sorted({r["seed"] for r in result["rows"]}) == [5, 6, 7]
    capsys.readouterr()
    assert main(["experiment", "ways", "--logic", str(two_ways), "--seed", "6", "--answers",
                 "4", "--policy", "frequencies", "--json", "--out", ""]) == 0
    alone = json.loads(capsys.readouterr().out)["rows"]
    assert [r for r in result["rows"] if r["seed"] == 6] == alone
    for m in result["means"]:
        runs = [r for r in result["rows"] if r["way"] == m["way"]]
        assert m["seeds"] == 3 and m["answers"] == 4
        assert m["mean"] == pytest.approx(sum(r["mean"] for r in runs) / 3)
        assert m["mean_every"] == pytest.approx(sum(r["mean_every"] for r in runs) / 3)
        assert m["led"] == sum(r["lead_after"] is not None for r in runs)
    table = (out / "ways.md").read_text()
    assert "seeds 5–7, means" in table and "of 3 seeds |" in table
    assert (out / "fig17_ways.png").stat().st_size > 0
    assert main(["experiment", "ways", "--logic", str(two_ways), "--seeds", "0",
                 "--out", ""]) != 0
    err = capsys.readouterr().err.strip()
    assert "--seeds 0: must be at least 1" in err and "\n" not in err
