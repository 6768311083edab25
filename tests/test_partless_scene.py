"""An object seen without any part (perception found none) is a valid scene: the engine
answers with its task marginals and no part-based candidates, in the engine and in the
stock problog tool alike."""
import subprocess
import sys
from pathlib import Path

from intent.engine import Engine
from intent.reasoner import Reasoner
from intent.rulebase import RuleBase

PROBLOG = Path(sys.executable).with_name("problog")


def test_an_object_without_parts_has_tasks_and_no_fused_candidates():
    scene = {"objects": [{"name": "mug", "confidence": 0.9, "parts": {}}]}
    engine = Engine(RuleBase.load())
    marginals = engine.compile(scene).evaluate()
    assert any(group == ("mug",) for group, _ in marginals.tasks)
    assert marginals.actions == {}
    assert Reasoner().rank(scene) == []


def test_stock_problog_runs_the_export_of_a_partless_scene(tmp_path):
    scene = {"objects": [{"name": "mug", "parts": {}}]}
    program = tmp_path / "partless.pl"
    program.write_text(Reasoner().export(scene))
    out = subprocess.run([str(PROBLOG), str(program)], capture_output=True, text=True,
                         timeout=120)
    assert out.returncode == 0, out.stderr
    assert "task(" in out.stdout
