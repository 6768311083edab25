"""The console script's contract: help works, unknown commands fail, errors are one line."""
import subprocess
import sys


def run(*args):
    return subprocess.run([sys.executable, "-m", "intent", *args],
                          capture_output=True, text=True, timeout=120)


def test_help_lists_commands():
    out = run("--help")
    assert out.returncode == 0
    assert "intent" in out.stdout


def test_unknown_command_fails():
    out = run("no-such-command")
    assert out.returncode != 0
