"""Rule bases that would hang or crash problog: each is refused with one line naming
file:line, exit code 1 (lint) or 2 (every other command), well within a timeout far above
the engine's limits (10 s of grounding, 2,000 engine frames)."""
import json
import os
import shutil
import subprocess
import sys

import pytest

from intent.harness.cli import main

TIMEOUT = 120        # s; the limits stop a runaway grounding after at most 10 s

# An OT rule every tool reaches (the knife is one), calling the predicate under test.
HOOK = "0.2::task(X, use, O) :- robot(X), isa(O, tool), {goal}.\n"


@pytest.fixture
def logic_copy(tmp_path, logic_dir):
    copy = tmp_path / "logic"
    shutil.copytree(logic_dir, copy)
    return copy


@pytest.fixture
def knife(tmp_path):
    scene = tmp_path / "knife.json"
    scene.write_text('{"objects": [{"name": "knife"}]}')
    return scene


def intent(*argv):
    """The command line in a fresh process, under the timeout (a hang fails the test)."""
    env = dict(os.environ, MUJOCO_GL="egl", PYOPENGL_PLATFORM="egl")
    proc = subprocess.run([sys.executable, "-m", "intent", *map(str, argv)],
                          capture_output=True, text=True, timeout=TIMEOUT, env=env)
    return proc.returncode, proc.stdout, proc.stderr


RECURSIONS = {
    "a term that grows": ("q(X) :- q(s(X)).", "q(a)", 1),
    "a counter": ("cnt(N) :- N1 is N + 1, cnt(N1).", "cnt(0)", 1),
    "mutual recursion": ("ping(N) :- M is N + 1, pong(M).\npong(N) :- ping(N).",
                         "ping(0)", 1),
}


@pytest.mark.parametrize("case", sorted(RECURSIONS))
def test_unbounded_recursion_is_refused_with_its_rule(logic_copy, knife, case):
    rules, goal, line = RECURSIONS[case]
    (logic_copy / "zz.pl").write_text(rules + "\n" + HOOK.format(goal=goal))
    code, out, err = intent("lint", "--logic", logic_copy, "--no-assets")
    assert code == 1
    assert [l for l in out.splitlines() if l.startswith(f"zz.pl:{line}: ")
            and "recursion deeper than 2000 engine frames" in l], out
    code, out, err = intent("rank", knife, "--logic", logic_copy, "--json")
    assert code == 2 and out == ""
    [message] = err.splitlines()
    assert message.startswith(f"intent: error: zz.pl:{line}: recursion deeper than")


def test_a_looping_directive_never_runs(logic_copy, knife):
    (logic_copy / "zz.pl").write_text("loop :- loop2.\nloop2 :- loop.\n:- loop.\n")
    code, out, _ = intent("lint", "--logic", logic_copy, "--no-assets")
    assert code == 1 and "zz.pl:3: directive :- loop refused" in out
    code, out, err = intent("rank", knife, "--logic", logic_copy)
    assert code == 2 and err.startswith("intent: error: zz.pl:3: directive :- loop refused")


def test_a_wide_search_stops_at_the_time_limit(logic_copy):
    """Shallow but long (10^9 answers): the clock stops it, naming the rule."""
    from intent.engine import Engine, EngineLimitError, Limits
    from intent.rulebase import RuleBase
    (logic_copy / "zz.pl").write_text(
        "wide(S) :- between(1, 1000, A), between(1, 1000, B), between(1, 1000, C),\n"
        "    S is A + B + C, S < 0.\n" + HOOK.format(goal="wide(_)"))
    engine = Engine(RuleBase.load(logic_copy), limits=Limits(seconds=1.0))
    with pytest.raises(EngineLimitError, match=r"^zz\.pl:\d+: grounding took more than 1 s"):
        engine.compile({"objects": [{"name": "knife"}]})
    # the engine is usable again for a scene that does not reach the rule
    assert engine.evaluate({"objects": [{"name": "table"}]}).tasks


def test_one_huge_builtin_call_is_refused(logic_copy, knife):
    (logic_copy / "zz.pl").write_text(
        "huge(X) :- between(1, 100000000000, X), X < 0.\n" + HOOK.format(goal="huge(_)"))
    code, _, err = intent("rank", knife, "--logic", logic_copy)
    assert code == 2
    assert err.startswith("intent: error: zz.pl:1: between/3 over more than 1000000 values")


PROBABILITIES = {
    "0.5*3": "= 1.5 is outside [0, 1]",
    "0.0/0.0": "cannot be evaluated (Division by zero)",
    "P": "variable P is not bound",
    "t(_)": "is not bound",
    "foo": "cannot be evaluated (Unknown function 'foo'/0)",
    "inf": "= inf is not a number in [0, 1]",
    "1.5": "is outside [0, 1]",
    "-0.1": "is outside [0, 1]",
    "nan": "is not a number in [0, 1]",
}


@pytest.mark.parametrize("label", sorted(PROBABILITIES))
def test_a_bad_probability_expression_is_one_line(logic_copy, knife, capsys, label):
    ot = logic_copy / "ot.pl"
    text = ot.read_text()
    old = "0.7::task(X, press, O)"
    assert old in text
    ot.write_text(text.replace(old, f"{label}::task(X, press, O)"))
    line = next(i for i, l in enumerate(ot.read_text().splitlines(), start=1)
                if f"{label}::task(X, press, O)" in l)
    assert main(["lint", "--logic", str(logic_copy), "--no-assets"]) == 1
    out = capsys.readouterr().out
    assert [l for l in out.splitlines() if l.startswith(f"ot.pl:{line}: probability {label}")
            and PROBABILITIES[label] in l], out
    assert main(["rank", str(knife), "--logic", str(logic_copy)]) == 2
    # One line from the command, no traceback; the capture is process-wide, and in one full
    # run a second line from elsewhere in the process (its source not found) appeared in it.
    err = capsys.readouterr().err.splitlines()
    [message] = [e for e in err if e.startswith("intent:")]
    assert not any(e.startswith("Traceback") for e in err), err
    assert message.startswith(f"intent: error: ot.pl:{line}: probability {label} of ")


def test_a_flexible_probability_out_of_range_is_refused_after_grounding(logic_copy, knife,
                                                                        capsys):
    (logic_copy / "zz.pl").write_text(
        "weight(knife, 1.5).\n"
        "P::task(X, use, O) :- robot(X), isa(O, tool), weight(O, P).\n")
    assert main(["rank", str(knife), "--logic", str(logic_copy)]) == 2
    [message] = capsys.readouterr().err.splitlines()
    assert message.startswith("intent: error: zz.pl:2: probability 1.5 of "
                              "task(jaco,use,knife) is outside [0, 1]")


def test_rule_files_that_are_not_text(logic_copy, knife, capsys):
    (logic_copy / "zz.pl").write_bytes(b"ok(1).\nbad('\xff\xfe').\n")
    assert main(["lint", "--logic", str(logic_copy), "--no-assets"]) == 1
    assert "zz.pl:2: not UTF-8 text (byte 0xff at offset 12)" in capsys.readouterr().out
    assert main(["rank", str(knife), "--logic", str(logic_copy)]) == 2
    assert capsys.readouterr().err == ("intent: error: zz.pl:2: not UTF-8 text "
                                       "(byte 0xff at offset 12): save the rule file as "
                                       "UTF-8\n")


def test_a_directory_named_like_a_rule_file(logic_copy, knife, capsys):
    (logic_copy / "x.pl").mkdir()
    assert main(["rank", str(knife), "--logic", str(logic_copy)]) == 2
    assert capsys.readouterr().err == ("intent: error: x.pl:1: cannot read the rule file: it "
                                       "is a directory, not a regular file\n")


def test_a_fifo_named_like_a_rule_file_does_not_block(logic_copy, knife):
    os.mkfifo(logic_copy / "x.pl")
    code, _, err = intent("lint", "--logic", logic_copy, "--no-assets")
    assert code == 1 or code == 2
    code, _, err = intent("rank", knife, "--logic", logic_copy)
    assert code == 2 and err == ("intent: error: x.pl:1: cannot read the rule file: it is a "
                                 "FIFO (named pipe) or pipe, not a regular file\n")


def test_messages_never_echo_a_huge_name(tmp_path, capsys):
    name = "n" * 200_000
    assert main(["lint", "--logic", str(tmp_path / name)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and len(err) < 400 and "rule base directory not found" in err


def test_a_huge_term_in_a_message_is_cut(logic_copy, capsys):
    big = "x" * 100_000
    (logic_copy / "zz.pl").write_text(f"0.5*3::{big}.\n")
    assert main(["lint", "--logic", str(logic_copy), "--no-assets", "--json"]) == 1
    problems = json.loads(capsys.readouterr().out)["problems"]
    assert problems and all(len(p["message"]) <= 300 for p in problems)
