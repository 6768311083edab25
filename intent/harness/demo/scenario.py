"""What the demo stages: the table, what the user points at, what the user wants.

The default scenario — the paper's own pair: the user points at the bottle and then the
mug and wants to pour from one into the other — is configuration (:data:`SCENARIOS`), the
one place in the demo that names objects and tasks; everything else comes from the rule
base and the robot world.
"""
from __future__ import annotations

from dataclasses import dataclass, replace
from pathlib import Path
from typing import Callable, TextIO

from intent.errors import IntentError
from intent.harness.chain import FRAMES_PER_TARGET


@dataclass(frozen=True)
class Scenario:
    """What the demo stages: the table, what the user points at and what the user wants."""

    attend: tuple[str, ...]            # pointed at, in this order (one object or two)
    intent: str                        # the simulated user's wish for them
    others: tuple[str, ...] = ()       # also on the table, never pointed at (distractors)
    seed: int = 0                      # world placements, laser wobble, tie-breaks
    liquid: tuple[tuple[str, int], ...] = ()   # (container, drops) filled before the start
    # The object the user points at when the robot asks for a second one (a wish whose
    # single-object sequence needs one, logic/second_object.pl); one of ``others``.
    second: str | None = None


# bottle+mug pourOut on seed 2: every link holds on it (docs/demo.md); on other seeds
# perception may miss the bottle or the mug or take one for another object, or the pose
# above the mug is out of the arm's reach; `intent demo --seed S` reports which.
SCENARIOS = {
    "pour": Scenario(attend=("bottle", "mug"), intent="pourOut", others=("remote", "knife"),
                     seed=2, liquid=(("bottle", 12),)),
}
DEFAULT_SCENARIO = "pour"
POINT_ATTEMPTS = 3          # times the user points before giving up (the robot showed wrong objects)


@dataclass
class DemoConfig:
    """One demo run. ``None`` fields take the default scenario's value."""

    attend: tuple[str, ...] | None = None
    intent: str | None = None
    others: tuple[str, ...] | None = None
    seed: int | None = None
    interactive: bool = False
    answers: TextIO | None = None          # --interactive: where the y/n lines come from
    say: Callable[[str], None] = print     # --interactive: where the prompts go
    frames_per_target: int = FRAMES_PER_TARGET
    attempts: int = POINT_ATTEMPTS         # pointing attempts (a new one when perception is wrong)
    weights: str | Path | None = None      # perception weights folder (None: the shipped ones)
    logic: str | Path | None = None
    profile: str | Path | None = None      # the user's profile: habits persist across runs
    out: Path | None = None
    video: bool = True
    threads: int = 1                       # torch threads for perception (the machine is shared)
    # The perception stage: (world, scenario, attempt, refused=()) -> chain.Perception,
    # ``refused`` the names the user refused at the earlier pointings. None: the shipped
    # networks on the rendered laser frames; another detector (or a test) may stand in.
    perception: Callable | None = None


def scenario_of(config: DemoConfig) -> Scenario:
    """The scenario ``config`` asks for: the default one with the given fields replaced.

    Without ``others`` the default scenario's distractors stand on the table, less the
    objects the user points at (:func:`stage` draws replacements). When the objects or the
    wish differ from the default, the liquid is chosen by :func:`stage` from the sequence
    the rule base gives the wish.
    """
    base = SCENARIOS[DEFAULT_SCENARIO]
    attend = tuple(config.attend) if config.attend is not None else base.attend
    scenario = replace(
        base, attend=attend,
        intent=config.intent if config.intent is not None else base.intent,
        others=(tuple(config.others) if config.others is not None
                else tuple(o for o in base.others if o not in attend)),
        seed=config.seed if config.seed is not None else base.seed)
    if (scenario.attend, scenario.intent) != (base.attend, base.intent):
        scenario = replace(scenario, liquid=())
    if not 1 <= len(scenario.attend) <= 2:
        raise IntentError(f"--objects {'+'.join(scenario.attend)}: the user points at one "
                          f"object or two, one after the other")
    return scenario


def stage(scenario: Scenario, config: DemoConfig, reasoner) -> Scenario:
    """The table of a checked scenario, completed from the rule base and the robot world:

    * default distractors that the user points at are replaced by others drawn (seeded)
      from the objects not pointed at, look-alikes first (:mod:`intent.harness.e2e.distractors`);
    * a wish whose sequence needs a second object (``logic/second_object.pl``) gets one:
      the first fitting object among the others, else one drawn from the fitting objects
      the world can stage and added to the table;
    * the liquid of a pour (``logic/staging.pl``), unless the scenario brings its own.

    With a person answering (``interactive``) the wish is unknown beforehand: only the
    distractors are completed, and a second object is looked for on the table when asked.
    """
    import numpy as np

    from intent.harness import chain
    from intent.harness.e2e.distractors import draw_distractors
    from robot.world import available_objects

    rulebase = reasoner.rulebase
    catalogue = available_objects()
    rng = np.random.default_rng([scenario.seed, 29])
    base = SCENARIOS[DEFAULT_SCENARIO]
    others = scenario.others
    if config.others is None and len(others) < len(base.others):
        others += draw_distractors(rulebase, catalogue, scenario.attend, rng,
                                   len(base.others) - len(others), exclude=others)
    scenario = replace(scenario, others=others)
    if config.interactive:
        return scenario
    wanted = chain.expected_candidate(reasoner, scenario.attend, scenario.intent)
    need = chain.second_object_needed(rulebase, wanted)
    expected = wanted
    if need is not None:
        def completes(o):
            return need.fits(rulebase, o) and chain.expected_candidate(
                reasoner, need.pair(o), need.rule.pair_task) is not None
        second = next((o for o in others if completes(o)), None)
        if second is None:
            pool = [o for o in rulebase.objects if o in catalogue and o not in scenario.attend
                    and o not in others and completes(o)]
            if not pool:
                raise IntentError(f"--intent {scenario.intent}: {need.request()} — no object "
                                  f"the robot world can stage fits")
            second = pool[int(rng.integers(len(pool)))]
            others += (second,)
        scenario = replace(scenario, others=others, second=second)
        expected = chain.expected_candidate(reasoner, need.pair(second), need.rule.pair_task)
    if not scenario.liquid and expected is not None:
        scenario = replace(scenario, liquid=tuple(
            chain.liquid_for(rulebase, expected["steps"]).items()))
    return scenario


def check_scenario(scenario: Scenario, rulebase) -> None:
    """Bad names are one-line errors naming the option and what is available."""
    from robot.world import available_objects

    catalogue = available_objects()
    names = scenario.attend + scenario.others
    for option, group in (("--objects", scenario.attend), ("--others", scenario.others)):
        for name in group:
            if name not in rulebase.objects:
                raise IntentError(f"{option} {name}: not an object of the rule base "
                                  f"(have {', '.join(rulebase.objects)})")
            if name not in catalogue:
                raise IntentError(f"{option} {name}: the robot world has no model of it "
                                  f"(have {', '.join(sorted(catalogue))})")
    repeated = sorted({n for n in names if names.count(n) > 1})
    if repeated:
        raise IntentError(f"--objects/--others: {', '.join(repeated)} named twice")
