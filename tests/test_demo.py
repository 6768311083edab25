"""The reasoning-only demo (``intent demo``) on a small setting."""
import json
import subprocess
import sys

import pytest

from intent.demo import DEFAULT_SCENE, DemoConfig, run_demo

SPEC_DEMO_KEYS = {"success", "scene", "candidates", "accepted", "execution", "images"}


def test_demo_summary_has_the_spec_shape_and_learns(tmp_path):
    summary = run_demo(DemoConfig(steps=12, out=tmp_path))
    assert SPEC_DEMO_KEYS <= set(summary)
    assert summary["execution"] == [] and summary["reasoning_only"] is True
    assert summary["success"] is True
    assert summary["scene"]["objects"][0]["name"] == DEFAULT_SCENE["objects"][0]["name"]
    # the ranked proposals carry their intervals, best first
    cands = summary["candidates"]
    assert [c["rank"] for c in cands] == list(range(1, len(cands) + 1))
    assert all(0.0 <= c["bel"] <= c["pl"] <= 1.0 for c in cands)
    assert summary["accepted"] in cands
    assert summary["accepted"]["task"] == summary["intended"]
    # the session taught the learner: every step recorded, probabilities moved
    steps = summary["session"]["steps"]
    assert len(steps) == 12 and all(s["proposals"] >= 1 for s in steps)
    assert steps[0]["p"] != steps[-1]["p"]
    for image in summary["images"]:
        assert (tmp_path / image.split("/")[-1]).stat().st_size > 1000
    assert json.loads((tmp_path / "summary.json").read_text())["success"] is True


def test_demo_is_seeded():
    a = run_demo(DemoConfig(steps=6, seed=4))
    b = run_demo(DemoConfig(steps=6, seed=4))
    assert a["session"] == b["session"] and a["candidates"] == b["candidates"]


def test_demo_json_on_the_command_line(tmp_path):
    out = subprocess.run([sys.executable, "-m", "intent", "demo", "--json", "--steps", "3",
                          "--out", str(tmp_path / "d")], capture_output=True, text=True,
                         timeout=120)
    assert out.returncode == 0, out.stderr
    summary = json.loads(out.stdout)
    assert SPEC_DEMO_KEYS <= set(summary) and summary["execution"] == []


def test_demo_with_a_bad_scene_is_one_line(tmp_path):
    bad = tmp_path / "scene.json"
    bad.write_text('{"objects": [{"name": "spaceship", "confidence": 0.9}]}')
    out = subprocess.run([sys.executable, "-m", "intent", "demo", "--scene", str(bad),
                          "--out", str(tmp_path / "d")], capture_output=True, text=True,
                         timeout=120)
    assert out.returncode == 2
    assert out.stderr.startswith("intent: error:") and out.stderr.count("\n") == 1
    assert "spaceship" in out.stderr
