"""What the experiments compare: each method with the habit learner and evidence policy it runs on.

A :class:`Variant` is a ranking method (:mod:`intent.harness.experiments.methods`) together
with the habit learner whose states it reads. The names are the report's rows:

* ``E1``, ``E2``, ``E3``, ``oracle``, ``random``, ``frequency`` — the standard methods on the
  run's learner (the default, Eq. 2, with the run's α and weight order); ``E3`` with the
  reasoning's default evidence policy, or the run's ``--policy``;
* ``E2[x]``, ``E3[x]`` — the same with another learner ``x`` of :data:`intent.habits.LEARNERS`
  (``E3[changepoint]``: the fusion on the changepoint learner), or ``eq2-<order>`` for Eq. 2
  with the other weight order (SPEC §5: "report both");
* ``E3[p]`` — E3 under another evidence policy ``p`` of :data:`intent.reasoning.policy.MODES`
  (``E3[point]`` is the paper's fixed-interval fusion on Eq. 2: the paper's E3 whole).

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


def default_learner() -> str:
    """The default learner, Eq. 2 (SPEC §5: the one that reproduces the paper)."""
    from intent.habits import DEFAULT_LEARNER
    return DEFAULT_LEARNER


def learner_names(config) -> list[str]:
    """The default learner first, then the others compared with it (``config.learners``,
    default every registered one)."""
    from intent.habits import LEARNERS
    names = list(config.learners) if config.learners is not None else list(LEARNERS)
    for name in names:
        if name not in LEARNERS:
            raise IntentError(f"learner {name!r}: known learners are {', '.join(LEARNERS)}")
    default = default_learner()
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
    """E1, E2, E3, oracle, random, frequency on the run's learner; E3 on the run's policy."""
    learner = default_learner()
    methods = standard_methods()
    methods["E3"] = Fused(policy=policy_names(config)[0])
    return [Variant(name, method, learner) for name, method in methods.items()]


def learning(config) -> list[Variant]:
    """E2 / E3 with every other learner, then E3 under every other evidence policy."""
    policy = policy_names(config)[0]
    default = default_learner()
    extra = [(f"eq2-{other}", default, {"order": other})
             for other in ("recent-first", "oldest-first") if other != config.order]
    extra += [(name, name, {}) for name in learner_names(config)[1:]]
    out = []
    for label, name, options in extra:
        out += [Variant(f"E2[{label}]", TaskOnly(), name, options),
                Variant(f"E3[{label}]", Fused(policy=policy), name, options)]
    out += [Variant(f"E3[{other}]", Fused(policy=other), default)
            for other in policy_names(config)[1:]]
    return out


def compared(config) -> list[Variant]:
    """Every variant of the ablation and the replications, in report order."""
    return standard(config) + learning(config)


__all__ = ["Variant", "default_learner", "learner_names", "build_learner", "policy_names",
           "standard", "learning", "compared"]
