"""`intent lint` on bad rule files: each kind of problem is reported as file:line."""
import json
import shutil

import pytest

from intent.harness.cli import main


def line_of(path, needle: str, occurrence: int = 1) -> int:
    seen = 0
    for i, line in enumerate(path.read_text().splitlines(), start=1):
        if needle in line:
            seen += 1
            if seen == occurrence:
                return i
    raise AssertionError(f"{needle!r} (occurrence {occurrence}) not in {path}")


@pytest.fixture
def logic_copy(tmp_path, logic_dir):
    copy = tmp_path / "logic"
    shutil.copytree(logic_dir, copy)
    return copy


def edit(path, old: str, new: str) -> None:
    text = path.read_text()
    assert old in text, old
    path.write_text(text.replace(old, new, 1))


def lint(directory, capsys, *extra):
    code = main(["lint", "--logic", str(directory), *extra])
    return code, capsys.readouterr().out


def test_the_stock_rule_base_is_clean(logic_dir, capsys):
    code, out = lint(logic_dir, capsys, "--json")
    assert code == 0
    assert json.loads(out) == {"directory": str(logic_dir), "ok": True, "problems": []}


CASES = {
    "syntax error": ("ot.pl", "0.3::task(X, push, O) :- robot(X), object(O).",
                     "0.3::task(X, push, O :- robot(X), object(O).",
                     "0.3::task(X, push, O :-", "syntax error"),
    "probability above 1": ("oa.pl", "0.95::action(X, cutWith",
                            "1.5::action(X, cutWith", "1.5::action(X, cutWith",
                            "probability 1.5 of action(X,cutWith,O,cuttingPart) is outside [0, 1]"),
    "negative probability": ("ot.pl", "0.7::task(X, press", "-0.2::task(X, press",
                             "-0.2::task(X, press", "outside [0, 1]"),
    "unknown class": ("ot.pl", "isa(O, controller)", "isa(O, controler)",
                      "isa(O, controler)", "unknown class 'controler'"),
    "class used as a predicate": ("ot.pl", "isa(O, controller)", "controller(O)",
                                  "0.7::task(X, press, O) :- robot(X), controller(O)",
                                  "unknown predicate controller/1"),
    "unknown part": ("oa.pl", "has_part(O, brushingPart).\n\n",
                     "has_part(O, brushingPart).\n0.4::action(X, grasp, O, bristlePart) :- "
                     "robot(X), has_part(O, bristlePart).\n\n",
                     "bristlePart) :-", "unknown part 'bristlePart'"),
    "unknown action": ("oa.pl", "0.95::action(X, press, O, buttonPart)",
                       "0.95::action(X, click, O, buttonPart)",
                       "action(X, click, O, buttonPart)", "unknown action 'click'"),
    "unknown part in a fusion rule": ("fusion.pl", "[part(O, buttonPart)],\n       [act(O, buttonPart, press)]",
                                      "[part(O, buttonPart)],\n       [act(O, knobPart, press)]",
                                      "fusion(r24, press", "unknown part 'knobPart' in act/3"),
    "duplicate rule id": ("fusion.pl", "fusion(r7, pass", "fusion(r6, pass",
                          ("fusion.pl", "fusion(r6, pass", 2),
                          "duplicate rule id r6 (first at fusion.pl:"),
    "derivable pair without a fusion rule": (
        "fusion.pl", "fusion(r24, press", "unused_rule(r24, press",
        ("ot.pl", "0.7::task(X, press, O)", 1),
        "task(press, remote) is derivable but no fusion rule"),
}


@pytest.mark.parametrize("case", sorted(CASES))
def test_a_bad_rule_file_fails_with_file_and_line(logic_copy, capsys, case):
    name, old, new, where, message = CASES[case]
    edit(logic_copy / name, old, new)
    code, out = lint(logic_copy, capsys)
    assert code == 1
    report, needle, occurrence = where if isinstance(where, tuple) else (name, where, 1)
    line = line_of(logic_copy / report, needle, occurrence)
    expected = f"{report}:{line}: "
    hits = [l for l in out.splitlines() if l.startswith(expected) and message in l]
    assert hits, f"no '{expected}...{message}' in:\n{out}"


def test_two_fusion_rules_for_one_pair(logic_copy, capsys):
    fusion = logic_copy / "fusion.pl"
    fusion.write_text(fusion.read_text() + "\nfusion(r99, press, [O], [part(O, buttonPart)], "
                      "[act(O, buttonPart, press)], [step(press, O, buttonPart, none)], "
                      "[0.8, 1.0], [e1(press, O, buttonPart)]) :- has_part(O, buttonPart).\n")
    code, out = lint(logic_copy, capsys, "--json")
    assert code == 1
    problems = json.loads(out)["problems"]
    assert {"file": "ot.pl", "line": line_of(logic_copy / "ot.pl", "0.7::task(X, press"),
            "message": "task(press, remote) has 2 fusion rules (r24, r99); it needs exactly "
                       "one (--alternatives accepts ways of doing a task side by side)"} \
        in problems


def test_a_bad_rule_interval_and_a_missing_default_part(logic_copy, capsys):
    edit(logic_copy / "fusion.pl", "[0.8, 1.0],\n       [e1(press", "[0.9, 0.8],\n       [e1(press")
    edit(logic_copy / "parts.pl", "default_part(switch, buttonPart).\n", "")
    code, out = lint(logic_copy, capsys)
    assert code == 1
    assert f"fusion.pl:{line_of(logic_copy / 'fusion.pl', 'fusion(r24')}: rule r24: interval" in out
    assert f"ontology.pl:{line_of(logic_copy / 'ontology.pl', 'object_class(switch')}: object " \
           "switch has no default_part" in out


def test_a_missing_directory_is_a_one_line_error(tmp_path, capsys):
    assert main(["lint", "--logic", str(tmp_path / "nowhere")]) == 2
    assert "rule base directory not found" in capsys.readouterr().err


def test_coverage_of_a_large_rule_base_checks_one_object_per_signature(tmp_path):
    from intent.harness import bench
    from intent.rulebase import COVERAGE_ALL_OBJECTS, RuleBase
    ctx = bench.BenchContext(scratch=tmp_path)
    big = bench._extended_rulebase(ctx, COVERAGE_ALL_OBJECTS + 20)
    assert big.lint() == []
    edit(big.directory / "fusion.pl", "fusion(r24, press", "unused_rule(r24, press")
    problems = [str(p) for p in RuleBase.load(big.directory).lint()]
    assert any("task(press, remote) is derivable but no fusion rule" in p for p in problems)


def test_fusion_steps_must_use_the_rules_parts_and_objects(logic_copy, capsys):
    edit(logic_copy / "fusion.pl", "[step(press, O, buttonPart, none)]",
         "[step(press, O, holdingPart, none)]")
    edit(logic_copy / "fusion.pl", "[e1(insertInTo, O, containingPart)]) :-\n    has_part(O, containingPart).",
         "[]) :-\n    has_part(O, containingPart).")
    code, out = lint(logic_copy, capsys)
    assert code == 1
    r24 = line_of(logic_copy / "fusion.pl", "fusion(r24")
    r23 = line_of(logic_copy / "fusion.pl", "fusion(r23")
    assert f"fusion.pl:{r24}: rule r24: step step(press,O,holdingPart,none) uses " \
           "part(O, holdingPart), which is not among the rule's parts" in out
    assert f"fusion.pl:{r23}: rule r23: 0 E1 targets for 1 objects" in out


def test_asset_parts_must_be_the_default_parts(logic_copy, capsys):
    from pathlib import Path
    parts = logic_copy / "parts.pl"
    edit(parts, "default_part(mug, holdingPart).\n", "")
    code, out = lint(logic_copy, capsys)
    assert code == 1
    asset = Path(__file__).resolve().parents[1] / "robot" / "assets" / "objects" / "mug.xml"
    asset_line = line_of(asset, 'name="parts"')
    fact = line_of(parts, "default_part(mug, containingPart)")
    assert f"robot/assets/objects/mug.xml:{asset_line}: mug's asset declares parts " \
           f"holdingPart containingPart, the rule base's default parts (parts.pl:{fact}) " \
           "are containingPart: only the asset has holdingPart" in out.splitlines()
    assert lint(logic_copy, capsys, "--no-assets")[0] == 0


def test_every_stock_asset_carries_its_default_parts():
    from robot.assets import declared_parts
    from intent.rulebase import RuleBase
    rb = RuleBase.load()
    declared = declared_parts()
    assert set(declared) <= set(rb.objects) and len(declared) == 13
    for name, (parts, path, line) in declared.items():
        assert set(parts) == set(rb.default_parts(name)) and line > 0, name
