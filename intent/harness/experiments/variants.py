"""What the experiments compare: each method with the habit learner and evidence policy it runs on.

A :class:`Variant` is a ranking method (:mod:`intent.harness.experiments.methods`) together
with the habit learner whose states it reads. The names are the report's rows:

* ``E1``, ``E2``, ``oracle``, ``random``, ``frequency`` — the standard methods on the paper's
  learner (Eq. 2 with the run's α and weight order); ``E3`` — the product's fused ranking:
  the reasoning's default evidence policy (or the run's ``--policy``) on the default habit
  learner of :mod:`intent.habits`, what a new profile gets;
* ``E2[x]``, ``E3[x]`` — E2 or E3 on another learner ``x`` of :data:`intent.habits.LEARNERS`
  (``E3[changepoint]``: the fusion on the changepoint learner), or ``eq2-<order>`` for Eq. 2 with the
  other weight order (SPEC §5: "report both");
* ``E3[p]`` — E3 under another evidence policy ``p`` of :data:`intent.reasoning.policy.MODES`;
  ``E3[point]``, the paper's fixed-interval fusion, runs on the paper's learner: the paper's
  E3 whole.

The learners come from the one registry, :mod:`intent.habits`; this module only says which
of them a run compares and how the run's settings reach Eq. 2.
"""
from __future__ import annotations

from dataclasses import dataclass, field

from intent.errors import IntentError
from intent.harness.experiments.methods import Fused, Method, TaskOnly, standard_methods


@dataclass(frozen=True)
class Variant:
    """A named method on a learner: ``learner`` a registry name, ``options`` its options
    beyond what the run sets (see :func:`build_learner`)."""

    name: str
    method: Method
    learner: str
    options: dict = field(default_factory=dict)

    @property
    def base(self) -> str:
        """The method without its bracket: ``E3`` for ``E3[dirichlet]``."""
        return self.name.split("[")[0]

    @property
    def plain(self) -> bool:
        """True for the standard methods on the run's own learner and policy."""
        return "[" not in self.name


def paper_learner() -> str:
    """The paper's learner (Eq. 2): E2's, and the habit figures'."""
    from intent.habits import PAPER_LEARNER
    return PAPER_LEARNER


def fused_learner() -> str:
    """E3's learner: the default of :mod:`intent.habits` (a new profile's)."""
    from intent.habits import DEFAULT_LEARNER
    return DEFAULT_LEARNER


def learner_names(config) -> list[str]:
    """The paper's learner first, then the others compared with it (``config.learners``,
    default every registered one)."""
    from intent.habits import LEARNERS
    names = list(config.learners) if config.learners is not None else list(LEARNERS)
    for name in names:
        if name not in LEARNERS:
            raise IntentError(f"learner {name!r}: known learners are {', '.join(LEARNERS)}")
    default = paper_learner()
    return [default, *[n for n in names if n != default]]


def build_learner(name: str, config, **options):
    """A fresh learner; Eq. 2 gets the run's α and weight order and the paper's initial 0.1.

    Other learners are built with their own defaults (``intent.habits``) unless ``options``
    say otherwise.
    """
    from intent.habits import make_learner
    if name == "eq2":
        options = {"alpha": config.alpha, "initial": 0.1, "order": config.order, **options}
    return make_learner(name, **options)


def policy_names(config) -> list[str]:
    """The run's E3 policy first, then the other evidence policies."""
    from intent.reasoning.policy import DEFAULT_MODE, MODES
    first = config.policy or DEFAULT_MODE
    if first not in MODES:
        raise IntentError(f"policy {first!r}: known evidence policies are {', '.join(MODES)}")
    return [first, *[m for m in MODES if m != first]]


def standard(config) -> list[Variant]:
    """E1, E2, oracle, random, frequency on the paper's learner; E3 on the run's policy and
    the default learner."""
    learner = paper_learner()
    methods = standard_methods()
    methods["E3"] = Fused(policy=policy_names(config)[0])
    return [Variant(name, method, fused_learner() if name == "E3" else learner)
            for name, method in methods.items()]


def learning(config) -> list[Variant]:
    """E2 / E3 with every other learner, then E3 under every other evidence policy."""
    policy = policy_names(config)[0]
    paper, fused = paper_learner(), fused_learner()
    extra = [(f"eq2-{other}", paper, {"order": other})
             for other in ("recent-first", "oldest-first") if other != config.order]
    extra += [(name, name, {}) for name in learner_names(config)]
    out = []
    for label, name, options in extra:
        if label != paper:
            out.append(Variant(f"E2[{label}]", TaskOnly(), name, options))
        if label != fused:
            out.append(Variant(f"E3[{label}]", Fused(policy=policy), name, options))
    # the paper's fusion on the paper's learner: the paper's E3 whole
    out += [Variant(f"E3[{other}]", Fused(policy=other), paper if other == "point" else fused)
            for other in policy_names(config)[1:]]
    return out


def compared(config) -> list[Variant]:
    """Every variant of the ablation and the replications, in report order."""
    return standard(config) + learning(config)


__all__ = ["Variant", "paper_learner", "fused_learner", "learner_names", "build_learner",
           "policy_names", "standard", "learning", "compared"]
