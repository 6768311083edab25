"""The interactive loop: propose in ranked order, read yes/no, learn, save (SPEC §1, §8).

One *round* is one time-step of the paper's protocol (SPEC §6.2): the candidates of the
scene are proposed best first until the user says yes; the yes is one feedback for the
habit learner (through :meth:`intent.reasoner.Reasoner.feedback`, which also saves the
profile).  A round in which every proposal is refused teaches nothing.  End of input (EOF)
or ``q`` stops cleanly: nothing confirmed before it is lost, because every yes is saved
before the next proposal is made.

Answers are read line by line, so the loop works the same with a person at a terminal and
with piped answers (``printf 'n\\ny\\n' | intent session scene.json --profile me.json``).
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable, TextIO

from intent.reasoning.fused import describe_steps

YES = frozenset({"y", "yes"})
NO = frozenset({"n", "no"})
QUIT = frozenset({"q", "quit", "exit"})


@dataclass
class Round:
    """What happened in one round: how many proposals, the accepted one, what was learned."""

    proposals: int = 0
    accepted: dict | None = None
    learned: dict | None = None     # Reasoner.feedback's report
    unsure: bool = False

    def to_dict(self) -> dict:
        return {"proposals": self.proposals, "accepted": self.accepted,
                "learned": self.learned, "unsure": self.unsure}


@dataclass
class SessionResult:
    rounds: list[Round] = field(default_factory=list)
    stopped: str = "done"           # "done" (rounds finished), "eof", "quit" or "empty"

    def to_dict(self) -> dict:
        return {"rounds": [r.to_dict() for r in self.rounds], "stopped": self.stopped}


def describe_candidate(candidate: dict) -> str:
    """``use knife+table: grasp holdingPart(knife), cutWith … [Bel 0.41, Pl 1.00, μ 0.05]``."""
    objects = "+".join(candidate["objects"])
    steps = describe_steps(_StepView(s) for s in candidate.get("steps", ()))
    return (f"{candidate['task']} {objects}: {steps}   "
            f"[Bel {candidate['bel']:.3f}, Pl {candidate['pl']:.3f}, μ {candidate['mu']:.3f}]")


class _StepView:
    """A SPEC §8 step dict seen with the attribute names of ``intent.engine.Step``."""

    def __init__(self, d: dict):
        self.action, self.object, self.part = d["action"], d["object"], d["part"]
        t = d.get("target")
        self.target = None if t is None else (t["object"], t["part"])


def _read_answer(answers: TextIO, say: Callable[[str], None]) -> str:
    """'y', 'n' or 'q'; 'q' also on EOF (reported as 'eof')."""
    while True:
        line = answers.readline()
        if line == "":
            return "eof"
        word = line.strip().lower()
        if word in YES:
            return "y"
        if word in NO:
            return "n"
        if word in QUIT:
            return "q"
        say(f"  please answer y or n (q to stop), not {line.strip()!r}")


def run_session(reasoner, scene, answers: TextIO, say: Callable[[str], None], *,
                rounds: int = 1) -> SessionResult:
    """Run ``rounds`` rounds (0: until EOF or q) on one scene.

    ``say`` prints one line for the user (the CLI sends it to stdout, or to stderr under
    ``--json``).  Returns what happened, round by round.
    """
    result = SessionResult()
    while rounds == 0 or len(result.rounds) < rounds:
        candidates = reasoner.rank(scene)
        current = Round(unsure=reasoner.unsure(candidates))
        result.rounds.append(current)
        say(f"round {len(result.rounds)}: {len(candidates)} candidate(s)"
            + ("; unsure (best μ below threshold)" if current.unsure else ""))
        if not candidates:
            # No fusion rule applies to this group: nothing to ask, now or in later rounds.
            say("  nothing to propose for this scene")
            result.stopped = "empty"
            return result
        for cand in candidates:
            current.proposals += 1
            say(f"  proposal {cand['rank']}: {describe_candidate(cand)}  accept? [y/n]")
            answer = _read_answer(answers, say)
            if answer in ("eof", "q"):
                result.stopped = "eof" if answer == "eof" else "quit"
                if current.proposals == 1 and current.accepted is None:
                    # Nothing was answered in this round: do not report it as a round.
                    result.rounds.pop()
                say("  stopped" + (" (end of input)" if answer == "eof" else ""))
                return result
            if answer == "y":
                current.accepted = cand
                current.learned = reasoner.feedback(scene, cand)
                for line in describe_learning(current.learned):
                    say("  " + line)
                break
        else:
            say("  no proposal accepted; nothing learned")
    return result


def describe_learning(report: dict) -> list[str]:
    """Lines for what :meth:`Reasoner.feedback` did (its report dict)."""
    group = "+".join(report["group"])
    lines = [f"learned: {report['task']} on {group}"]
    before, after = report.get("before", {}), report["after"]
    priors = report.get("priors", {})
    for task in after:
        b = before.get(task)
        old = f"{b:.3f}" if b is not None else f"(prior {priors.get(task, float('nan')):.3f})"
        lines.append(f"  p({task} | {group}) {old} -> {after[task]:.3f}")
    if report.get("saved"):
        lines.append(f"saved profile {report['saved']}")
    else:
        lines.append("no profile: learned in memory only")
    return lines


__all__ = ["Round", "SessionResult", "run_session", "describe_candidate", "describe_learning"]
