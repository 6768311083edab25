"""The perception commands: figures as JSON on stdout, one-line errors for bad options."""
import json
import subprocess
import sys

from perception.predictor import DEFAULT_WEIGHTS


def intent(*args):
    return subprocess.run([sys.executable, "-m", "intent", *args], capture_output=True,
                          text=True, timeout=300)


def test_perception_eval_json_has_the_spec_keys():
    out = intent("perception-eval", "--n", "2", "--seed", "7", "--frames", "6", "--json",
                 "--dwell-frames", "4", "--dwell-tolerance", "1")
    assert out.returncode == 0, out.stderr
    figures = json.loads(out.stdout)
    for key in ("object_accuracy", "part_miou", "laser_hit_rate", "fps", "n"):
        assert key in figures
    assert figures["n"] == 2 and figures["frames"] == 12
    assert figures["dwell"] == {"frames": 4, "tolerance": 1}
    for key in ("object_accuracy", "part_miou", "laser_hit_rate", "oracle_hit_rate",
                "visible_oracle_hit_rate"):
        assert 0.0 <= figures[key] <= 1.0
    assert figures["visible_oracle_hit_rate"] <= figures["oracle_hit_rate"]
    assert sum(figures["misses"].values()) <= figures["laser_trials"]
    assert figures["fps"] > 0
    assert figures["seeds"][0] >= 10 ** 9            # the evaluation seed range


def test_a_spot_on_a_surface_at_the_sensor_ceiling_is_not_visible():
    import numpy as np

    from perception.evaluate import spot_visible
    from perception.spot import SpotStyle, draw_spot

    style = SpotStyle("red", 2.5, 4.5, 0.85, 0.8)
    for value, visible in ((120, True), (255, False)):
        clean = np.full((40, 50, 3), value, np.uint8)
        drawn = draw_spot(clean, (20.0, 18.0), style)
        assert spot_visible(clean, drawn, 20.0, 18.0, style.core_radius) is visible
    grey = np.full((40, 50, 3), 120, np.uint8)
    assert not spot_visible(grey, grey, 20.0, 18.0, 2.5)       # nothing drawn
    assert not spot_visible(grey, grey, -9.0, 18.0, 2.5)       # outside the frame


def test_perception_eval_bad_options_are_one_line_errors(tmp_path):
    for args in (["--n", "0"], ["--seed", "-1"], ["--frames", "0"], ["--weights", str(tmp_path)],
                 ["--dwell-frames", "0"], ["--dwell-tolerance", "-1"]):
        out = intent("perception-eval", *args)
        assert out.returncode == 2, (args, out.stderr)
        assert out.stderr.startswith("intent: error:") and out.stderr.count("\n") == 1


def test_shipped_weights_are_small_and_name_their_classes():
    meta = json.loads((DEFAULT_WEIGHTS / "model.json").read_text())
    assert meta["objects"] and meta["parts"]
    total = sum(p.stat().st_size for p in DEFAULT_WEIGHTS.iterdir())
    assert total < 5 * 2 ** 20


def test_train_perception_smoke(tmp_path):
    """A tiny run (6 views, 1 epoch) writes loadable weights with the names beside them."""
    out = intent("train-perception", "--n", "6", "--epochs", "1", "--threads", "1",
                 "--balanced-spots", "0.5", "--out", str(tmp_path), "--json")
    assert out.returncode == 0, out.stderr
    summary = json.loads(out.stdout)
    assert summary["history"] and (tmp_path / "model.pt").is_file()
    config = json.loads((tmp_path / "model.json").read_text())["training"]["config"]
    assert config["balanced_spot_p"] == 0.5 and config["n"] == 6
    bad = intent("train-perception", "--balanced-spots", "1.5", "--out", str(tmp_path))
    assert bad.returncode == 2 and "--balanced-spots 1.5" in bad.stderr
    from perception.predictor import Predictor

    predictor = Predictor(tmp_path, threads=1)
    assert predictor.labels.objects == tuple(json.loads((tmp_path / "model.json").read_text())["objects"])


def test_train_perception_skip_network_retrains_only_the_verifier(tmp_path):
    """--skip-network leaves the network's weights byte for byte and records the new
    verifier in model.json, keeping the earlier record under "replaced"."""
    import shutil

    for name in ("model.pt", "model.json"):
        shutil.copy(DEFAULT_WEIGHTS / name, tmp_path / name)
    before = (tmp_path / "model.pt").read_bytes()
    out = intent("train-perception", "--n", "6", "--skip-network", "--verifier-epochs", "1",
                 "--skip-second-look", "--out", str(tmp_path), "--json")
    assert out.returncode == 0, out.stderr
    summary = json.loads(out.stdout)
    assert summary["spot_verifier"]["positives"] > 0 and (tmp_path / "spot.pt").is_file()
    assert (tmp_path / "model.pt").read_bytes() == before
    record = json.loads((tmp_path / "model.json").read_text())["training"]["spot_verifier"]
    assert record["candidates"] == summary["spot_verifier"]["candidates"]
    assert record["command"].startswith("intent train-perception --n 6 --skip-network")
    assert record["replaced"] == json.loads(
        (DEFAULT_WEIGHTS / "model.json").read_text())["training"]["spot_verifier"]
    none = intent("train-perception", "--skip-network", "--skip-verifier", "--skip-second-look",
                  "--out", str(tmp_path))
    assert none.returncode == 2 and "nothing to train" in none.stderr


def test_train_perception_second_look_alone_keeps_the_network_and_records_the_run(tmp_path):
    """--skip-network --skip-verifier trains only the second look, on the masks of the
    network in --out; a network trained anew with --skip-second-look removes the stale one."""
    import shutil

    for name in ("model.pt", "model.json", "spot.pt"):
        shutil.copy(DEFAULT_WEIGHTS / name, tmp_path / name)
    before = {n: (tmp_path / n).read_bytes() for n in ("model.pt", "spot.pt")}
    out = intent("train-perception", "--n", "6", "--skip-network", "--skip-verifier",
                 "--second-look-epochs", "1", "--out", str(tmp_path), "--json")
    assert out.returncode == 0, out.stderr
    look = json.loads(out.stdout)["second_look"]
    assert look["windows"] >= 6 and look["epochs"] == 1 and look["per_view"] == 2
    assert {n: (tmp_path / n).read_bytes() for n in before} == before
    record = json.loads((tmp_path / "model.json").read_text())["training"]["second_look"]
    assert record["windows"] == look["windows"]
    from perception.predictor import Predictor

    assert Predictor(tmp_path).second_look is not None
    again = intent("train-perception", "--n", "6", "--epochs", "1", "--skip-verifier",
                   "--skip-second-look", "--init", str(tmp_path), "--out", str(tmp_path))
    assert again.returncode == 0, again.stderr
    assert "second_look.pt" in again.stderr and not (tmp_path / "second_look.pt").exists()
    assert Predictor(tmp_path).second_look is None


def test_perception_eval_demo_like_rows_on_a_tiny_setting(tmp_path):
    """--staged-trials: the demo-like evaluation, per row and per object in attention order."""
    rows = tmp_path / "rows.csv"
    rows.write_text("objects,task\nmug,\nbottle+mug,pourOut\n")
    out = intent("perception-eval", "--n", "0", "--staged-trials", "1", "--rows", str(rows),
                 "--seed", "101", "--json")
    assert out.returncode == 0, out.stderr
    figures = json.loads(out.stdout)
    assert figures["seed_role"] == "validation" and "object_accuracy" not in figures
    staged = figures["staged"]
    assert [r["row"] for r in staged["rows"]] == ["mug", "bottle+mug:pourOut"]
    pair = staged["rows"][1]
    assert len(pair["position_accuracy"]) == 2 and pair["trials"] == 1
    assert len(pair["detail"][0]["distractors"]) == 2
    assert pair["correct"] <= min(pair["position_accuracy"]) * pair["trials"] + 1e-9
    assert staged["per_object"]["mug"]["pointed"] == 2
    assert set(staged["per_object"]["mug"]["by_position"]) == {"1", "2"}
    assert sum(r["correct"] for r in staged["rows"]) / 2 == staged["selection_accuracy"]
    from perception.synth import USER_VIEW_SIZE

    assert staged["frame_size"] == list(USER_VIEW_SIZE)      # the user's camera
    assert staged["frames"] == 8 * 3 - 8 * sum(d["hidden"] * len(r["objects"])
                                               for r in staged["rows"] for d in r["detail"])
    bad = tmp_path / "bad.csv"
    bad.write_text("objects,task\nmug+spoon,use\n")
    err = intent("perception-eval", "--staged-trials", "1", "--rows", str(bad))
    assert err.returncode == 2 and "bad.csv:2:" in err.stderr and err.stderr.count("\n") == 1
    err = intent("perception-eval", "--n", "0")
    assert err.returncode == 2 and "--n 0" in err.stderr


def test_staged_rows_hold_the_liquid_their_task_pours_by_the_rule_base():
    from intent.harness.commands.perception_eval import _with_liquid
    from perception.staging import Row, stage

    pour, place, alone = _with_liquid([Row(("bottle", "mug"), "pourOut"),
                                       Row(("knife", "table"), "place"), Row(("mug",))], None)
    assert pour.liquid == (("bottle", 12),)          # logic/staging.pl: pourWith pours
    assert place.liquid == () and alone.liquid == ()
    assert stage(pour, seed=3).liquid == {"bottle": 12}
