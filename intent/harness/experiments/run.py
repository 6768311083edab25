"""The experiments of SPEC §6.3, each a function from a :class:`Config` to a JSON-able dict.

=========  ==================================================================  ===========
name       what it measures                                                    paper
=========  ==================================================================  ===========
habits     learned p per task over the time-steps, per group, habit switching  Figs. 7, 8
timesteps  test interactions after 5, 15, 50 and all training steps          Fig. 9
lr         p(use-knife) over time for α ∈ {0.01, 0.05, 0.1, 0.4, 0.7}           Fig. 10
ablation   E1 / E2 / E3 / oracle / random / frequency after full training,    Figs. 11-13,
           and the learners and evidence policies side by side                 Table 12
replica-   the ablation, learners, policies and training lengths on 10 fresh    (ours)
tions      seeds of the simulated subjects, paired per seed
all        all of the above from shared training runs, plus report.md
ways       for a rule base that gives a task several ways: how fast each policy  (ours)
           learns the user's way (:mod:`.ways`; not in ``all``)
=========  ==================================================================  ===========

A *stream* is the list of subjects in the order their habits are lived (habit switching):
the ``--records`` files in the order given, or the simulated subjects 1, 2, 3. Results are
given per subject of the stream and pooled over it; the first subject is the paper's
"initial habit learning" from scratch, the others start from what the previous subject
taught. ``single`` pools the one-object groups, ``multi`` the attention-ordered pairs.

What is compared (methods × learners × evidence policies) is
:mod:`intent.harness.experiments.variants`; every count comes from the one loop of
:mod:`intent.harness.experiments.measure`; the replications' paired arithmetic is
:mod:`intent.harness.experiments.replications`.
"""
from __future__ import annotations

import json
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Callable, Sequence

from intent.errors import IntentError
from intent.harness.experiments import replications as replicated
from intent.harness.experiments import subjects as simulated
from intent.harness.experiments import variants as compared
from intent.harness.experiments.measure import FULL, length_labels, measure
from intent.harness.experiments.methods import TaskOnly
from intent.harness.experiments.progress import Progress
from intent.harness.experiments.protocol import SubjectData, SubjectRun, evaluate, learn, summary
from intent.harness.experiments.records import format_group, read_records, write_records

EXPERIMENTS = ("habits", "timesteps", "lr", "ablation", "replications", "all", "ways")
#: The replications' seeds start here: declared for the final figures before they were run,
#: and used to choose nothing (the policies' settings were chosen on seeds 100-119).
REPLICATION_SEED = 1000


@dataclass
class Config:
    """Everything an experiment run depends on; the defaults are the paper's setting."""

    records: Sequence[Path] = ()          # empty: the simulated subjects
    n_subjects: int = 3
    records_per_group: int = simulated.RECORDS_PER_GROUP
    seed: int = 0
    rounds: int = 5
    test_size: int = simulated.TEST_SIZE
    alpha: float = 0.1
    order: str = "recent-first"           # Eq. 2's i = 1: the most recent feedback
    steps: tuple[int, ...] = (5, 15, 50)
    alphas: tuple[float, ...] = (0.01, 0.05, 0.1, 0.4, 0.7)
    lr_focus: tuple = simulated.LR_FOCUS
    learners: tuple[str, ...] | None = None   # None: every registered learner
    policy: str | None = None             # E3's evidence policy (None: the default)
    replications: int = 10                # seeds of the simulated subjects (replications)
    replication_seed: int = REPLICATION_SEED  # the first of them
    logic: str | None = None
    out: Path | None = None
    progress: bool = True
    ways_answers: int = 12                # ways: answers for the task with ways, per run
    ways_between: int = 1                 # ways: other tasks' answers after each of them
    ways_consistency: float = 1.0         # ways: p that an answer wants the user's way
    ways_seeds: int = 1                   # ways: seeds from ``seed``


@dataclass
class Context:
    """What the experiments of one run share: the rule base, the stream, the learned runs."""

    config: Config
    kb: object
    stream: list[SubjectData]
    _runs: dict = field(default_factory=dict)
    bar: Progress | None = None
    #: the user's frequencies along the stream, shared by every learner's run (``learn``)
    _users: dict = field(default_factory=dict)

    def runs(self, learner_name: str | None = None, **options) -> list[SubjectRun]:
        """The stream learned by ``learner_name`` (default: the default learner; memoised:
        one training per learner)."""
        learner_name = learner_name or compared.default_learner()
        learner = compared.build_learner(learner_name, self.config, **options)
        key = (learner_name, json.dumps(learner.options(), sort_keys=True))
        if key not in self._runs:
            self._runs[key] = learn(self.kb, self.stream, learner,
                                    test_size=self.config.test_size,
                                    progress=self.bar.advance if self.bar else None,
                                    users=self._users)
        return self._runs[key]

    def label(self, text: str) -> None:
        if self.bar is not None:
            self.bar.set_label(text)


# -- the stream ---------------------------------------------------------------------------

def build_stream(config: Config) -> list[SubjectData]:
    """The records files in order, or the simulated subjects of ``config.seed``."""
    if config.records:
        stream = []
        for path in config.records:
            name = Path(path).stem
            names = [s.name for s in stream]
            if name in names:                  # the same file twice is a valid stream
                name = f"{name}#{names.count(name) + 1}"
            stream.append(SubjectData(name, read_records(path), None))
        return stream
    stream = []
    for index, subject in enumerate(simulated.subjects(config.n_subjects)):
        records = simulated.generate(subject, config.seed, index, config.records_per_group)
        stream.append(SubjectData(subject.name, records, subject.distributions))
    return stream


def make_context(config: Config) -> Context:
    from intent.harness.experiments.knowledge import KnowledgeBase
    stream = build_stream(config)
    kb = KnowledgeBase(config.logic)
    for subject in stream:
        kb.check_records(subject.records)
    return Context(config, kb, stream)


# -- experiments --------------------------------------------------------------------------

def habits_experiment(ctx: Context) -> dict:
    """Figs. 7/8: the learned p of every task of every group after each training step."""
    ctx.label("habits")
    runs = ctx.runs()
    groups = {}
    for group in _groups(runs):
        tasks = ctx.kb.group(group).tasks
        series = {t: [] for t in tasks}
        truth = []
        boundaries = []
        for run in runs:
            g = run.groups.get(group)
            if g is None:
                continue
            states = g.states if not series[tasks[0]] else g.states[1:]
            for state in states:
                for t in tasks:
                    series[t].append(state.habits.get(t))
            boundaries.append(len(series[tasks[0]]) - 1)
            truth.append({"subject": run.name, "source": g.truth_source, "p": g.truth})
        groups[format_group(group)] = {"single": len(group) == 1, "tasks": list(tasks),
                                       "p": series, "boundaries": boundaries[:-1],
                                       "truth": truth}
    return {"experiment": "habits", "learner": compared.default_learner(),
            "alpha": ctx.config.alpha,
            "order": ctx.config.order, "subjects": [r.name for r in runs], "groups": groups}


def lengths(config: Config) -> list:
    """The training lengths the experiments test after: the Fig. 9 steps and the full one."""
    return [*config.steps, FULL]


def measured(ctx: Context, variants, seed: int) -> dict:
    """``{name: Measured}`` of every variant on ``ctx``'s stream (the one loop)."""
    out = {}
    for variant in variants:
        ctx.label(variant.name)
        out[variant.name] = measure(ctx, variant, seed=seed, lengths=lengths(ctx.config))
    return out


def timesteps_experiment(ctx: Context, counts: dict | None = None) -> dict:
    """Fig. 9: test interactions after 5, 15, 50 training steps and after all of them (E2,
    E3, every learner and policy, the oracle and the frequency baseline).

    ``all`` pools the single objects and the groups; ``expected`` is each kind's mean over
    its groups of the test's count in expectation under the oracle's distribution.
    ``counts``: already measured variants.
    """
    ctx.label("timesteps")
    cfg = ctx.config
    variants = [v for v in compared.compared(cfg) if v.name not in ("E1", "random")]
    counts = counts or measured(ctx, variants, cfg.seed)
    labels = length_labels(lengths(cfg))
    base = ctx.runs()
    # A step past a group's training records means "after all of them" (see train_sizes).
    per_subject = [{"subject": run.name, "single": {}, "multi": {}, "all": {},
                    "expected": {"single": {}, "multi": {}},
                    "train_sizes": {format_group(g): len(r.train)
                                    for g, r in run.groups.items()}}
                   for run in base]
    for variant in variants:
        m = counts[variant.name]
        for k, entry in enumerate(per_subject):
            by_kind = m.steps[k]
            for kind in ("single", "multi"):
                entry[kind][variant.name] = {label: summary(by_kind[kind][label])
                                             for label in labels}
                entry["expected"][kind][variant.name] = {
                    label: summary(m.expected[k][kind][label])["mean"] for label in labels}
            entry["all"][variant.name] = {
                label: summary(by_kind["single"][label] + by_kind["multi"][label])
                for label in labels}
    first = per_subject[0]
    return {"experiment": "timesteps", "steps": list(cfg.steps), "lengths": labels,
            "rounds": cfg.rounds, "subject": first["subject"], "single": first["single"],
            "multi": first["multi"], "all": first["all"], "expected": first["expected"],
            "train_sizes": first["train_sizes"], "per_subject": per_subject}


def lr_experiment(ctx: Context, required: bool = True) -> dict:
    """Fig. 10: p(focus task) over time for each α, initial learning and habit switching.

    Also the E2 test interactions after full training per α, pooled over the stream.
    Without records of the focus group this is an error, or (``required=False``, inside
    ``all``) a result that says it was skipped.
    """
    ctx.label("lr")
    cfg = ctx.config
    group, task = tuple(cfg.lr_focus[0]), cfg.lr_focus[1]
    if not any(group in {r.group for r in s.records} for s in ctx.stream):
        reason = f"no records of group {format_group(group)} in the stream"
        if required:
            raise IntentError(f"lr: {reason}")
        return {"experiment": "lr", "group": format_group(group), "task": task,
                "skipped": reason}
    series, boundaries, interactions = {}, [], {}
    e2 = TaskOnly()
    for alpha in cfg.alphas:
        runs = ctx.runs(compared.default_learner(), alpha=alpha)
        p, bounds = [], []
        for run in runs:
            g = run.groups.get(group)
            if g is None:
                continue
            states = g.states if not p else g.states[1:]
            p.extend(s.habits.get(task) for s in states)
            bounds.append(len(p) - 1)
        series[str(alpha)] = p
        boundaries = bounds[:-1]
        values = [v for run in runs for g in run.groups.values()
                  for v in evaluate(e2, ctx.kb, g, rounds=cfg.rounds, seed=cfg.seed)]
        interactions[str(alpha)] = summary(values)
    runs = ctx.runs()
    truth = [{"subject": r.name, "p": r.groups[group].truth.get(task)}
             for r in runs if group in r.groups]
    return {"experiment": "lr", "group": format_group(group), "task": task,
            "alphas": list(cfg.alphas), "p": series, "boundaries": boundaries,
            "truth": truth, "E2_after_training": interactions}


def ablation_experiment(ctx: Context, counts: dict | None = None) -> dict:
    """Table 12, Figs. 11-13: every method after full training; learners and policies beside.

    Each method's entry holds the test interactions pooled over the stream (``mean``,
    ``std``, ``n``), ``per_group``, ``per_subject``, and ``training``: the interactions of
    the training records themselves, each predicted before it was learned — what the user
    lived through while the system learned, habit switches included. ``counts``: already
    measured variants.
    """
    ctx.label("ablation")
    cfg = ctx.config
    variants = compared.compared(cfg)
    counts = counts or measured(ctx, variants, cfg.seed)
    oracle_sources = ", ".join(sorted({g.truth_source for r in ctx.runs()
                                       for g in r.groups.values()}))
    result: dict = {"single": {}, "multi": {}}
    for variant in variants:
        m = counts[variant.name]
        for kind in ("single", "multi"):
            entry = summary(m.test[kind])
            entry["per_group"] = {g: summary(v) for g, v in m.per_group[kind].items()}
            entry["per_subject"] = {s: summary(v) for s, v in m.per_subject[kind].items()}
            entry["training"] = summary(m.lived[kind])
            if variant.name == "oracle":
                entry["source"] = oracle_sources
            result[kind][variant.name] = entry
    return result


def replication_seeds(config: Config) -> list[int]:
    """The replications' seeds: ``replication_seed``, +1, … (``replications`` of them)."""
    return [config.replication_seed + k for k in range(max(1, config.replications))]


def replications_experiment(ctx: Context) -> dict:
    """The ablation, the learners, the policies and the training lengths again on
    ``replications`` fresh seeds of the simulated subjects, paired per seed.

    Per method: the mean and spread over seeds of the per-seed mean interactions (test after
    full training, the training records as lived, the first subject's test after each
    training length); how often each claim holds; each variant's paired difference from its
    plain method; and the fusion's paired differences (E3 against E2, against E2 with the
    best other learner, against the oracle); and the fusion claims judged on each set of ten
    seeds, for E3 and for the oracle in its place (:func:`replicated.set_verdicts`). With
    ``--records`` there is one data set only, so there is nothing to replicate.
    """
    ctx.label("replications")
    cfg = ctx.config
    if cfg.records:
        return {"experiment": "replications", "seeds": [],
                "note": "records files are one data set: nothing to replicate"}
    seeds = replication_seeds(cfg)
    per_seed = []
    for seed in seeds:
        sub_cfg = replace(cfg, seed=seed, out=None)
        sub = Context(sub_cfg, ctx.kb, build_stream(sub_cfg), bar=ctx.bar)
        per_seed.append(replicated.seed_entry(seed, measured(sub, compared.compared(sub_cfg),
                                                             seed)))
    return {"experiment": "replications", "seeds": seeds, "per_seed": per_seed,
            **replicated.aggregate(per_seed, length_labels(lengths(cfg)))}


def all_experiments(ctx: Context) -> dict:
    counts = measured(ctx, compared.compared(ctx.config), ctx.config.seed)
    return {"habits": habits_experiment(ctx), "timesteps": timesteps_experiment(ctx, counts),
            "lr": lr_experiment(ctx, required=False),
            "ablation": ablation_experiment(ctx, counts),
            "replications": replications_experiment(ctx)}


RUNNERS: dict[str, Callable[[Context], dict]] = {
    "habits": habits_experiment, "timesteps": timesteps_experiment, "lr": lr_experiment,
    "ablation": ablation_experiment, "replications": replications_experiment,
    "all": all_experiments}


def run_experiment(name: str, config: Config) -> dict:
    """Run one experiment (or ``all``); write its figures, JSON (and report) to ``out``."""
    if name == "ways":
        return _ways_experiment(config)
    if name not in RUNNERS:
        raise IntentError(f"experiment {name!r}: expected one of {', '.join(EXPERIMENTS)}")
    ctx = make_context(config)
    ctx.bar = Progress(_work(name, ctx), f"experiment {name}", enabled=config.progress)
    try:
        result = RUNNERS[name](ctx)
    finally:
        ctx.bar.close()
    if config.out is not None:
        write_outputs(name, result, config, ctx)
    return result


def _ways_experiment(config: Config) -> dict:
    """The ways experiment reads a rule base the others refuse (several fusion rules for a
    task), so it runs on Reasoners of its own, without the shared training runs."""
    from intent.harness.experiments import ways
    result = ways.run_ways(config.logic, seed=config.seed, answers=config.ways_answers,
                           between=config.ways_between, consistency=config.ways_consistency,
                           policies=(config.policy,) if config.policy else None,
                           seeds=config.ways_seeds)
    if config.out is not None:
        out = Path(config.out)
        out.mkdir(parents=True, exist_ok=True)
        _write_part(out, "ways", result)
        (out / "ways.md").write_text(ways.table(result))
    return result


def write_outputs(name: str, result: dict, config: Config, ctx: Context) -> list[Path]:
    """PNG figures and JSON per experiment; ``all`` adds report.md. The simulated subjects
    the experiment measured go to ``subjects/`` as records files; ``replications`` measures
    only its own seeds' subjects (regenerated from the seeds), so it writes none."""
    from intent.harness.experiments import report
    out = Path(config.out)
    out.mkdir(parents=True, exist_ok=True)
    parts = result if name == "all" else {name: result}
    written = []
    if not config.records and name != "replications":
        written += [write_records(out / "subjects" / f"{s.name}.csv", s.records)
                    for s in ctx.stream]
    for part, data in parts.items():
        written += _write_part(out, part, data)
    if name == "all":
        written.append(report.write(result, out, describe(config, ctx)))
    elif name == "replications" and result.get("seeds"):
        written.append(report.write_replications(result, out))
    return written


def _write_part(out: Path, part: str, data: dict) -> list[Path]:
    """One experiment's ``<part>.json`` and its PNG figures in ``out``."""
    from intent.harness.experiments import figures
    path = out / f"{part}.json"
    path.write_text(json.dumps(data, indent=1) + "\n")
    return [path, *figures.draw(part, data, out)]


def describe(config: Config, ctx: Context) -> dict:
    """The run's settings, for the report and the JSON files."""
    return {"records": [str(p) for p in config.records] or "simulated subjects",
            "subjects": [s.name for s in ctx.stream], "seed": config.seed,
            "rounds": config.rounds, "test_size": config.test_size, "alpha": config.alpha,
            "order": config.order, "records_per_group": config.records_per_group,
            "policy": compared.policy_names(config)[0], "learner": compared.default_learner(),
            "replications": config.replications,
            "replication_seeds": [] if config.records else replication_seeds(config)}


def _groups(runs: Sequence[SubjectRun]) -> list[tuple]:
    seen: list[tuple] = []
    for run in runs:
        for group in run.groups:
            if group not in seen:
                seen.append(group)
    singles = [g for g in seen if len(g) == 1]
    return singles + [g for g in seen if len(g) > 1]


def _work(name: str, ctx: Context) -> int:
    """Training steps the run will do (one learner pass over the stream per learner)."""
    steps = sum(len(s.records) for s in ctx.stream)
    learners = len(compared.learner_names(ctx.config)) + 1   # and Eq. 2's other order
    passes = {"habits": 1, "timesteps": learners, "lr": 1 + len(ctx.config.alphas),
              "ablation": learners}
    reps = 0 if ctx.config.records else max(1, ctx.config.replications)
    passes["replications"] = learners * reps
    passes["all"] = passes["lr"] + learners * (1 + reps) - 1
    return steps * passes[name]


__all__ = ["EXPERIMENTS", "Config", "Context", "run_experiment", "make_context",
           "build_stream", "habits_experiment", "timesteps_experiment", "lr_experiment",
           "ablation_experiment", "replications_experiment", "all_experiments",
           "replication_seeds", "lengths"]
