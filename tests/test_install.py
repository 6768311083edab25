"""The rule files are found from an installed (non-editable) package, not only a checkout."""
import json
import subprocess
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]

PROBE = """
import json, intent, intent.rulebase as rulebase
from intent.engine import Engine
rb = rulebase.RuleBase.load()
m = Engine(rb).evaluate({"objects": [{"name": "knife"}]})
print(json.dumps({"intent": intent.__file__, "logic": str(rb.directory),
                  "objects": len(rb.objects), "use": m.tasks[(("knife",), "use")]}))
"""


def test_an_installed_package_finds_its_rule_files(tmp_path):
    target = tmp_path / "site"
    build = subprocess.run(
        [sys.executable, "-m", "pip", "install", "-q", "--no-deps", "--no-build-isolation",
         "--disable-pip-version-check", "--target", str(target), str(REPO)],
        capture_output=True, text=True, timeout=300, cwd=tmp_path)
    assert build.returncode == 0, build.stderr
    assert sorted(p.name for p in (target / "intent" / "logic").glob("*.pl")) == sorted(
        p.name for p in (REPO / "logic").glob("*.pl"))
    run = subprocess.run([sys.executable, "-c", PROBE], capture_output=True, text=True,
                         timeout=120, cwd=tmp_path,
                         env={"PYTHONPATH": str(target), "PATH": "/usr/bin:/bin"})
    assert run.returncode == 0, run.stderr
    out = json.loads(run.stdout)
    assert Path(out["intent"]).is_relative_to(target)
    assert Path(out["logic"]) == target / "intent" / "logic"
    assert out["objects"] == 13 and abs(out["use"] - 0.9) < 1e-12
