"""The project's main job on embedded defaults — for now its reasoning part only.

``intent demo`` (and ``make demo``) runs, with no argument and in a few seconds:

1. **scene** — the SPEC §8 example scene: the user's laser is on a knife, detected with
   confidence 0.97, its holding part at 0.93 and its cutting part at 0.88. (Until the
   perception issue extends the demo, the scene is this embedded one rather than a
   rendered and recognised image.)
2. **proposals** — the fused ranking (E3) of a user nobody knows yet: every candidate
   action sequence with its belief interval [Bel, Pl] and confidence μ.
3. **a simulated user session** — simulated subject 1 (``intent.experiments.subjects``)
   lives ``steps`` time-steps with the knife: each time it intends a task drawn from its
   habits, the system proposes in ranked order, the user refuses until the right one comes
   up, and its yes teaches the habit learner (``Reasoner.feedback``, Eq. 2).
4. **confirmation** — the user's most habitual task as its last intention; the system's
   proposals after learning, the one the user accepts, and how many proposals that took.
5. **figures** — the intervals before and after learning, the learned habits and the
   proposals per time-step, written to ``--out``.

``execution`` is empty and ``success`` says only that the reasoning part worked (the
accepted sequence was found among the proposals): the robot issue adds the Jaco executing
the accepted sequence in MuJoCo, and perception the rendered scene, to this same summary.
"""
from __future__ import annotations

import json
import random
from dataclasses import dataclass
from pathlib import Path

#: The embedded scene: SPEC §8's example (objects in attention order, part confidences).
DEFAULT_SCENE = {"objects": [{"name": "knife", "confidence": 0.97,
                              "parts": {"holdingPart": 0.93, "cuttingPart": 0.88}}]}
DEFAULT_STEPS = 30
DEFAULT_SUBJECT = 0          # index into intent.experiments.subjects.SUBJECTS


@dataclass
class DemoConfig:
    scene: dict | None = None        # None: DEFAULT_SCENE
    steps: int = DEFAULT_STEPS
    subject: int = DEFAULT_SUBJECT
    seed: int = 0
    logic: str | None = None
    out: Path | None = None


def user_habits(scene, reasoner, subject_index: int) -> tuple[dict, str]:
    """The simulated user's task distribution for the scene's focus group.

    The subject's documented distribution when it has one for this group; otherwise every
    task the rule base derives for the group, equally likely.
    """
    from intent.experiments import subjects
    group = tuple(scene.group)
    subject = subjects.SUBJECTS[subject_index]
    tasks = reasoner.priors(scene)
    if group in subject.distributions:
        dist = {t: p for t, p in subject.distribution(group).items() if t in tasks}
        total = sum(dist.values())
        if total > 0:
            return {t: p / total for t, p in dist.items()}, subject.name
    return {t: 1.0 / len(tasks) for t in tasks}, "uniform"


def _proposals_until(ranked: list[dict], task: str) -> tuple[int, dict | None]:
    """How many proposals until the candidate of ``task`` comes up, and that candidate."""
    for k, cand in enumerate(ranked, start=1):
        if cand["task"] == task:
            return k, cand
    return len(ranked), None


def run_demo(config: DemoConfig | None = None) -> dict:
    """Run the demo; returns the SPEC §8 demo summary (plus the session's details)."""
    from intent.habits import Eq2Learner
    from intent.reasoner import Reasoner

    config = config or DemoConfig()
    reasoner = Reasoner(config.logic, profile=None, seed=config.seed,
                        learner=Eq2Learner(alpha=0.1, initial="prior"))
    scene = reasoner.scene(config.scene if config.scene is not None else DEFAULT_SCENE)
    habits, source = user_habits(scene, reasoner, config.subject)
    rng = random.Random(f"demo|{config.seed}")
    tasks, weights = list(habits), [habits[t] for t in habits]

    before = reasoner.rank(scene)
    history = []
    for step in range(1, config.steps + 1):
        intended = rng.choices(tasks, weights)[0]
        ranked = reasoner.rank(scene)
        proposals, accepted = _proposals_until(ranked, intended)
        learned = reasoner.feedback(scene, accepted) if accepted is not None else None
        history.append({"step": step, "intended": intended, "proposals": proposals,
                        "p": dict(learned["after"]) if learned else {}})

    # The confirmation shown at the end is the user's most habitual task: the case the
    # learning is for (every other case was lived, and counted, in the session above).
    intended = max(tasks, key=lambda t: habits[t])
    after = reasoner.rank(scene)
    proposals, accepted = _proposals_until(after, intended)
    summary = {
        "success": accepted is not None,
        "scene": scene.to_dict(),
        "candidates": after,
        "accepted": accepted,
        "execution": [],
        "images": [],
        "reasoning_only": True,
        "intended": intended,
        "proposals": proposals,
        "unsure": reasoner.unsure(after),
        "before_learning": before,
        "session": {"user": source, "habits": habits, "steps": history},
    }
    if config.out is not None:
        out = Path(config.out)
        out.mkdir(parents=True, exist_ok=True)
        summary["images"] = [str(p) for p in draw(summary, out)]
        (out / "summary.json").write_text(json.dumps(summary, indent=1) + "\n")
    return summary


def draw(summary: dict, out: Path) -> list[Path]:
    """Two PNGs: the proposals' intervals before/after learning; the session over time."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from intent.experiments.records import format_group

    group = format_group(tuple(o["name"] for o in summary["scene"]["objects"]))
    fig, axes = plt.subplots(1, 2, figsize=(11, 3.8), sharex=True)
    for ax, key, title in ((axes[0], "before_learning", "(a) a new user"),
                           (axes[1], "candidates", f"(b) after {len(summary['session']['steps'])}"
                                                   " time-steps")):
        cands = summary[key]
        labels = [f"{c['rule']} {c['task']}" for c in cands][::-1]
        bels = [c["bel"] for c in cands][::-1]
        pls = [c["pl"] for c in cands][::-1]
        ax.barh(labels, [p - b for b, p in zip(bels, pls)], left=bels, color="#9ecae1",
                edgecolor="k", lw=0.4)
        ax.scatter(bels, labels, color="#08519c", zorder=3, s=12)
        for y, c in enumerate(cands[::-1]):
            ax.text(1.01, y, f"μ={c['mu']:.2f}", va="center", fontsize=7)
        ax.set_xlim(0, 1.15)
        ax.set_title(f"{title}: proposals for {group}, best on top", fontsize=9)
        ax.set_xlabel("belief interval: bar [Bel, Pl], dot Bel")
    first = _save(fig, out / "demo_proposals.png")

    steps = summary["session"]["steps"]
    fig, axes = plt.subplots(1, 2, figsize=(11, 3.4))
    tasks = list(summary["session"]["habits"])
    for task in tasks:
        axes[0].plot([s["step"] for s in steps], [s["p"].get(task) for s in steps],
                     label=f"{task} (true {summary['session']['habits'][task]:.2f})")
    axes[0].set_title(f"learned p(task) for {group}, user {summary['session']['user']}",
                      fontsize=9)
    axes[0].set_xlabel("time-step")
    axes[0].set_ylim(0, 1)
    axes[0].legend(fontsize=7)
    axes[1].bar([s["step"] for s in steps], [s["proposals"] for s in steps], color="#2ca02c")
    axes[1].set_title("proposals until the user's yes", fontsize=9)
    axes[1].set_xlabel("time-step")
    axes[1].set_ylabel("interactions")
    second = _save(fig, out / "demo_session.png")
    return [first, second]


def _save(fig, path: Path) -> Path:
    import matplotlib.pyplot as plt
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def describe(summary: dict) -> str:
    """The human-readable account of a demo run."""
    def steps_text(c):
        return ", ".join(_step_text(s) for s in c["steps"])

    scene = summary["scene"]
    lines = ["scene: " + "; ".join(
        f"{o['name']} ({o['confidence']:.2f}: "
        + ", ".join(f"{p} {c:.2f}" for p, c in o.get("parts", {}).items()) + ")"
        for o in scene["objects"])]
    lines.append("proposals for a new user (fused OT + OA + D-S):")
    lines += [f"  {c['rank']:>2}. [{c['bel']:.3f}, {c['pl']:.3f}] μ={c['mu']:.3f}  "
              f"{c['task']:<9} {steps_text(c)}" for c in summary["before_learning"]]
    steps = summary["session"]["steps"]
    counts = [s["proposals"] for s in steps]
    half = max(1, len(counts) // 3)
    lines.append(f"simulated user ({summary['session']['user']}), {len(steps)} time-steps: "
                 f"mean proposals {sum(counts[:half]) / half:.2f} over the first {half}, "
                 f"{sum(counts[-half:]) / half:.2f} over the last {half}")
    lines.append("proposals after learning:")
    lines += [f"  {c['rank']:>2}. [{c['bel']:.3f}, {c['pl']:.3f}] μ={c['mu']:.3f}  "
              f"{c['task']:<9} {steps_text(c)}" for c in summary["candidates"]]
    acc = summary["accepted"]
    if acc is not None:
        lines.append(f"the user wants to {summary['intended']}: accepted proposal "
                     f"{summary['proposals']} — {acc['rule']}: {steps_text(acc)}")
    else:
        lines.append(f"the user wants to {summary['intended']}: no proposal matched")
    lines.append("execution: none yet (reasoning-only demo; the robot part extends it)")
    if summary["images"]:
        lines.append("images: " + ", ".join(summary["images"]))
    lines.append(f"success (reasoning): {summary['success']}")
    return "\n".join(lines)


def _step_text(step: dict) -> str:
    text = step["action"]
    if step.get("part"):
        text += f" {step['part']}({step['object']})"
    target = step.get("target")
    if target:
        text += (f" → {target['part']}({target['object']})" if target.get("part")
                 else f" → {target['object']}")
    return text


__all__ = ["DEFAULT_SCENE", "DemoConfig", "run_demo", "describe", "draw", "user_habits"]
