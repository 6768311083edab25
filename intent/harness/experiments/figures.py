"""The experiments' figures as PNG files (matplotlib, Agg backend: no display needed).

Each function takes the JSON-able dict its experiment returned (so a figure can be redrawn
from the committed ``*.json`` alone) and writes PNGs named after the paper's figures.
"""
from __future__ import annotations

from pathlib import Path

from intent.harness.experiments.replications import set_rows

#: The report's method order and colours (the paper's three, the bound, the baselines).
METHOD_ORDER = ("E1", "E2", "E3", "oracle", "random", "frequency")
COLOURS = {"E1": "#d62728", "E2": "#1f77b4", "E3": "#2ca02c", "oracle": "#7f7f7f",
           "random": "#bcbd22", "frequency": "#9467bd"}


def _pyplot():
    import matplotlib
    matplotlib.use("Agg")               # no display: render to files only
    import matplotlib.pyplot as plt
    return plt


def _save(fig, path: Path) -> Path:
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    _pyplot().close(fig)
    return path


def habits_figures(data: dict, out: Path) -> list[Path]:
    """Figs. 7 (single objects) and 8 (groups): p per task over the time-steps.

    As in the paper: one row per group, one column per subject of the stream (left the
    initial learning, then each habit switch); dashed lines are the subject's true p.
    """
    plt = _pyplot()
    written = []
    for single, name, title in ((True, "fig7_habits_single.png", "single objects"),
                                (False, "fig8_habits_multi.png", "multi-object groups")):
        groups = {g: d for g, d in data["groups"].items() if d["single"] == single}
        if not groups:
            continue
        columns = max(len(d["truth"]) for d in groups.values())
        fig, axes = plt.subplots(len(groups), columns, figsize=(4.2 * columns + 1,
                                                                2.5 * len(groups)),
                                 squeeze=False, sharey=True)
        for row, (gname, d) in enumerate(groups.items()):
            length = len(d["p"][d["tasks"][0]])
            starts, ends = [0, *d["boundaries"]], [*d["boundaries"], length - 1]
            for col in range(columns):
                ax = axes[row, col]
                if col >= len(d["truth"]):
                    ax.axis("off")
                    continue
                xs = range(starts[col], ends[col] + 1)
                for task in d["tasks"]:
                    ys = [float("nan") if v is None else v
                          for v in d["p"][task][starts[col]:ends[col] + 1]]
                    line, = ax.plot(xs, ys, label=task, lw=1.3)
                    truth = d["truth"][col]["p"].get(task)
                    if truth is not None:
                        ax.hlines(truth, starts[col], ends[col], colors=line.get_color(),
                                  linestyles="--", lw=0.8, alpha=0.7)
                ax.set_title(f"{gname}, {d['truth'][col]['subject']}", fontsize=9)
                ax.set_ylim(0, 1)
                if row == len(groups) - 1:
                    ax.set_xlabel("training time-step of this group")
                if col == 0:
                    ax.set_ylabel("learned p")
            axes[row, 0].legend(fontsize=7, ncol=2, loc="upper right")
        fig.suptitle(f"Habit learning and switching, {title} (Eq. 2, α = {data['alpha']}, "
                     f"{data['order']}; dashed: the subject's true p)", fontsize=10)
        written.append(_save(fig, out / name))
    return written


def _bars(ax, labels, series: dict[str, list], errors: dict[str, list], title: str):
    import numpy as np
    names = list(series)
    width = 0.8 / max(1, len(names))
    x = np.arange(len(labels))
    for k, name in enumerate(names):
        means = [np.nan if v is None else v for v in series[name]]
        errs = [0 if e is None else e for e in errors[name]]
        base = name.split("[")[0]
        ax.bar(x + (k - (len(names) - 1) / 2) * width, means, width, yerr=errs,
               capsize=2, label=name, color=COLOURS.get(name, None if base == name
                                                         else COLOURS.get(base)),
               alpha=1.0 if base == name else 0.55, edgecolor="k", lw=0.4)
    ax.set_xticks(x)
    ax.set_xticklabels(labels, fontsize=8)
    ax.set_ylabel("interactions (mean ± std)")
    ax.set_title(title, fontsize=9)
    ax.legend(fontsize=7, ncol=3)
    ax.set_ylim(bottom=0)


def timesteps_figure(data: dict, out: Path) -> list[Path]:
    """Fig. 9: test interactions after 5, 15, 50 training steps."""
    plt = _pyplot()
    fig, axes = plt.subplots(1, 2, figsize=(10, 3.8))
    steps = [str(s) for s in data["steps"]]
    for ax, kind, title in ((axes[0], "single", "(a) single objects"),
                            (axes[1], "multi", "(b) multi-object groups")):
        # the paper's E2 with E3, the bound and the counting baseline; learners: fig. 14
        methods = {m: v for m, v in data[kind].items() if "[" not in m}
        series = {m: [methods[m][s]["mean"] for s in steps] for m in methods}
        errors = {m: [methods[m][s]["std"] for s in steps] for m in methods}
        _bars(ax, [f"after {s} steps" for s in steps], series, errors,
              f"{title}, {data['subject']}, {data['rounds']} rounds")
    return [_save(fig, out / "fig9_timesteps.png")]


def lr_figure(data: dict, out: Path) -> list[Path]:
    """Fig. 10: p(focus task) per α, (a) initial learning, (b) habit switching."""
    if data.get("skipped"):
        return []
    plt = _pyplot()
    first_end = data["boundaries"][0] if data["boundaries"] else None
    fig, axes = plt.subplots(1, 2 if first_end is not None else 1, figsize=(11, 3.8),
                             squeeze=False)
    label = f"p({data['task']}-{data['group']})"
    for alpha in data["alphas"]:
        ys = [float("nan") if v is None else v for v in data["p"][str(alpha)]]
        end = first_end + 1 if first_end is not None else len(ys)
        axes[0, 0].plot(range(end), ys[:end], label=f"α = {alpha}", lw=1.2)
        if first_end is not None:
            axes[0, 1].plot(range(first_end, len(ys)), ys[first_end:], label=f"α = {alpha}",
                            lw=1.2)
    n = len(data["p"][str(data["alphas"][0])])
    starts, ends = [0, *data["boundaries"]], [*data["boundaries"], n - 1]
    for k, (start, end, t) in enumerate(zip(starts, ends, data["truth"])):
        if t["p"] is not None:
            ax = axes[0, 0] if k == 0 or first_end is None else axes[0, 1]
            ax.hlines(t["p"], start, end, colors="k", linestyles="--", lw=0.9,
                      label="true p" if k < 2 else None)
    axes[0, 0].set_title(f"(a) initial learning: {label}, {data['truth'][0]['subject']}",
                         fontsize=9)
    if first_end is not None:
        for b in data["boundaries"]:
            axes[0, 1].axvline(b, color="k", ls=":", lw=1)
        axes[0, 1].set_title("(b) habit switching: "
                             + " → ".join(t["subject"] for t in data["truth"]), fontsize=9)
    for ax in axes[0]:
        ax.set_xlabel("training time-step of this group")
        ax.set_ylabel(label)
        ax.set_ylim(0, 1)
        ax.legend(fontsize=7)
    return [_save(fig, out / "fig10_lr.png")]


def _per_group_figure(data: dict, method: str, path: Path, title: str) -> Path:
    plt = _pyplot()
    fig, axes = plt.subplots(1, 2, figsize=(10, 3.6))
    for ax, kind, sub in ((axes[0], "single", "(a) single objects"),
                          (axes[1], "multi", "(b) multi-object groups")):
        entry = data[kind].get(method, {})
        groups = entry.get("per_group", {})
        names = list(groups)
        means = [groups[g]["mean"] for g in names]
        stds = [groups[g]["std"] for g in names]
        ax.bar(names, means, yerr=stds, capsize=3, color=COLOURS.get(method),
               edgecolor="k", lw=0.4)
        mean = entry.get("mean")
        if mean is not None:
            ax.axhline(mean, color="k", ls="--", lw=1, label=f"mean {mean:.3f}")
            ax.legend(fontsize=7)
        ax.set_title(sub, fontsize=9)
        ax.set_ylabel("interactions (mean ± std)")
        ax.set_ylim(bottom=0)
    fig.suptitle(title, fontsize=10)
    return _save(fig, path)


def ablation_figures(data: dict, out: Path) -> list[Path]:
    """Figs. 11 (E1 per group), 12 (E3 per group), 13 (ablation), and the learners."""
    plt = _pyplot()
    written = [
        _per_group_figure(data, "E1", out / "fig11_action_intent.png",
                          "Action intent (E1: OA only) after full training"),
        _per_group_figure(data, "E3", out / "fig12_action_sequence.png",
                          "Action-sequence intent (E3: OT + OA + D-S) after full training"),
    ]
    fig, axes = plt.subplots(1, 2, figsize=(10, 3.8))
    for ax, kind, title in ((axes[0], "single", "(a) single objects"),
                            (axes[1], "multi", "(b) multi-object groups")):
        names = [m for m in METHOD_ORDER if m in data[kind]]
        means = [data[kind][m]["mean"] for m in names]
        stds = [data[kind][m]["std"] for m in names]
        ax.bar(names, [0 if m is None else m for m in means],
               yerr=[0 if s is None else s for s in stds], capsize=3,
               color=[COLOURS[m] for m in names], edgecolor="k", lw=0.4)
        for k, m in enumerate(means):
            if m is not None:
                ax.text(k, m + 0.05, f"{m:.2f}", ha="center", fontsize=7)
        ax.set_title(title, fontsize=9)
        ax.set_ylabel("interactions (mean ± std)")
        ax.set_ylim(bottom=0)
    fig.suptitle("Ablation after full training (Table 12)", fontsize=10)
    written.append(_save(fig, out / "fig13_ablation.png"))

    variants = [k for k in data["single"] if "[" in k]
    if variants:
        fig, axes = plt.subplots(1, 2, figsize=(12, 4.2))
        for ax, kind, title in ((axes[0], "single", "(a) single objects"),
                                (axes[1], "multi", "(b) multi-object groups")):
            names = [n for n in ("E2", "E3", *variants, "frequency", "oracle")
                     if n in data[kind]]
            series = {n: [data[kind][n]["mean"], data[kind][n]["training"]["mean"]]
                      for n in names}
            errors = {n: [data[kind][n]["std"], data[kind][n]["training"]["std"]]
                      for n in names}
            _bars(ax, ["test, after full training", "training records (lived)"], series,
                  errors, title)
        fig.suptitle("Habit learners side by side (plain E2 = Eq. 2, plain E3 = the "
                     "default learner)", fontsize=10)
        written.append(_save(fig, out / "fig14_learners.png"))
    return written


def replications_figure(data: dict, out: Path) -> list[Path]:
    """Per method: each seed's mean test interactions (dots) and their mean (bar)."""
    if not data.get("seeds"):
        return []
    plt = _pyplot()
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.2))
    for ax, kind, title in ((axes[0], "single", "(a) single objects"),
                            (axes[1], "multi", "(b) multi-object groups")):
        methods = data[kind]["methods"]
        names = [m for m in METHOD_ORDER if m in methods]
        names += [m for m in methods if m not in names]
        means = [methods[m]["test"]["mean"] for m in names]
        colours = [COLOURS.get(m, COLOURS.get(m.split("[")[0], "#cccccc")) for m in names]
        ax.bar(range(len(names)), means, color=colours, edgecolor="k", lw=0.4,
               alpha=0.75)
        for k, m in enumerate(names):
            ys = [e[kind][m]["test"] for e in data["per_seed"]]
            ax.scatter([k] * len(ys), ys, color="k", s=8, zorder=3)
        ax.set_xticks(range(len(names)))
        ax.set_xticklabels(names, rotation=35, ha="right", fontsize=7)
        ax.set_ylabel("mean interactions per seed")
        ax.set_title(f"{title}: {len(data['seeds'])} seeds of the three subjects", fontsize=9)
        ax.set_ylim(bottom=0)
    fig.suptitle("Replications: the ablation on regenerated subjects (dots = seeds)",
                 fontsize=10)
    return [_save(fig, out / "fig15_replications.png"), *fusion_figure(data, out),
            *claims_figure(data, out)]


def fusion_figure(data: dict, out: Path) -> list[Path]:
    """E3 − E2 and E3[point] − E2 per seed after each training length and lived (dots),
    their mean (bar), the mean in expectation under the truth (diamonds): below 0 the fusion
    needs fewer interactions than the habits alone."""
    per_seed = data.get("per_seed") or []
    if not per_seed or "steps" not in per_seed[0]:
        return []
    plt = _pyplot()
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.2))
    for ax, kind, title in ((axes[0], "single", "(a) single objects"),
                            (axes[1], "multi", "(b) multi-object groups")):
        lengths = list(per_seed[0]["steps"][kind].get("E2", {}))
        labels = [f"after {n}" for n in lengths] + ["lived"]
        others = [m for m in ("E3", "E3[point]") if m in per_seed[0][kind]]
        width = 0.8 / max(1, len(others))
        for j, name in enumerate(others):
            diffs = [[e["steps"][kind][name][n] - e["steps"][kind]["E2"][n] for e in per_seed]
                     for n in lengths]
            diffs.append([e[kind][name]["training"] - e[kind]["E2"]["training"]
                          for e in per_seed])
            xs = [k + (j - (len(others) - 1) / 2) * width for k in range(len(labels))]
            colour = COLOURS["E3"] if name == "E3" else "#98df8a"
            ax.bar(xs, [sum(d) / len(d) for d in diffs], width=width * 0.9, color=colour,
                   edgecolor="k", lw=0.4, alpha=0.8, label=f"{name} − E2")
            for x, d in zip(xs, diffs):
                ax.scatter([x] * len(d), d, color="k", s=7, zorder=3)
            if "expected" in per_seed[0]:     # the same without the test records' noise
                expected = [sum(e["expected"][kind][name][n] - e["expected"][kind]["E2"][n]
                                for e in per_seed) / len(per_seed) for n in lengths]
                ax.scatter(xs[:len(lengths)], expected, marker="D", s=28, color="#d62728",
                           edgecolor="k", lw=0.4, zorder=4,
                           label=None if j else "in expectation under the truth (mean)")
        ax.axhline(0.0, color="k", lw=0.8)
        ax.set_xticks(range(len(labels)))
        ax.set_xticklabels(labels, fontsize=8)
        ax.set_ylabel("paired difference, interactions per record")
        ax.set_title(title, fontsize=9)
        ax.legend(fontsize=8)
    fig.suptitle(f"The fusion against habits alone, paired per seed ({len(per_seed)} seeds, "
                 "dots): the first subject's test after each training length, and every "
                 "training record as lived; below 0 = fewer interactions", fontsize=9)
    return [_save(fig, out / "fig16_fusion_paired.png")]


def claims_figure(data: dict, out: Path) -> list[Path]:
    """For a run of two or more sets of seeds: per fusion claim, on how many sets it holds
    for E3 and for the oracle in E3's place (what the truth itself meets); none otherwise."""
    sets = {kind: (data.get(kind, {}).get("fusion") or {}).get("sets") for kind in
            ("single", "multi")}
    if not sets["single"] or sets["single"]["E3"]["of"] < 2:
        return []
    plt = _pyplot()
    fig, axes = plt.subplots(1, 2, figsize=(12, 3.6), sharey=True)
    for ax, kind, title in ((axes[0], "single", "(a) single objects"),
                            (axes[1], "multi", "(b) multi-object groups")):
        judged = sets[kind]
        if not judged:
            ax.set_visible(False)
            continue
        rows = set_rows(judged)
        claims = [claim for claim, _ in rows]
        ys = range(len(claims))
        for j, (method, colour) in enumerate((("E3", COLOURS["E3"]),
                                              ("oracle", COLOURS["oracle"]))):
            held = [counts[method] for _, counts in rows]
            ax.barh([y + (0.2 if j else -0.2) for y in ys], held, height=0.38, color=colour,
                    edgecolor="k", lw=0.4, label=f"{method} ({judged[method]['all']} sets "
                                                 "meet all)")
        ax.set_yticks(list(ys))
        ax.set_yticklabels([f"… {c}" for c in claims], fontsize=8)
        ax.invert_yaxis()
        ax.set_xlim(0, judged["E3"]["of"])
        ax.set_xlabel(f"sets of {judged['E3']['size']} seeds on which the claim holds "
                      f"(of {judged['E3']['of']})")
        ax.set_title(title, fontsize=9, pad=20)
        ax.legend(fontsize=8, loc="lower left", bbox_to_anchor=(0.0, 1.0), ncol=2,
                  frameon=False)
    fig.suptitle(f"The fusion claims on each set of {sets['single']['E3']['size']} of the "
                 f"{len(data['seeds'])} seeds: E3, and the oracle in its place", fontsize=10)
    return [_save(fig, out / "fig18_claims_by_set.png")]


def ways_figure(data: dict, out: Path) -> list[Path]:
    """For a task with several ways, one column per (group, task, the user's way), a line per
    evidence policy: the interactions of each of the task's answers (top) and the running
    mean of every answer, the other tasks' too (bottom), each the mean over the seeds; none
    for a rule base without ways."""
    panels: dict[tuple, dict[str, list]] = {}
    for row in data["rows"]:
        panels.setdefault((row["group"], row["task"], row["way"]), {}).setdefault(
            row["policy"], []).append(row)
    if not panels:
        return []
    plt = _pyplot()
    fig, axes = plt.subplots(2, len(panels), figsize=(5 * len(panels), 6.4), squeeze=False)
    seeds = data["seeds"]
    for k, ((group, task, way), policies) in enumerate(panels.items()):
        top, bottom = axes[0][k], axes[1][k]
        for policy, rows in policies.items():
            counts = _mean_lists([r["interactions"] for r in rows])
            top.plot(range(1, len(counts) + 1), counts, marker="o", ms=3, label=policy)
            running = _mean_lists([_running_mean(_in_answer_order(
                r["interactions"], r["between_interactions"], data["between"])) for r in rows])
            bottom.plot(range(1, len(running) + 1), running, label=policy)
        mean = "" if seeds == 1 else f", mean of {seeds} seeds"
        top.set_title(f"{task}({group}) the user's way: {way}{mean}", fontsize=9)
        top.set_xlabel(f"answer for {task} ({data['between']} other between)")
        top.set_ylabel("interactions")
        top.legend(fontsize=7)
        bottom.set_xlabel("answer (every task)")
        bottom.set_ylabel("mean interactions so far")
    return [_save(fig, out / "fig17_ways.png")]


def _mean_lists(lists: list[list]) -> list[float]:
    return [sum(values) / len(values) for values in zip(*lists)]


def _running_mean(values: list) -> list[float]:
    return [sum(values[:n]) / n for n in range(1, len(values) + 1)]


def _in_answer_order(task_counts: list, between_counts: list, between: int) -> list:
    """The ways experiment's interactions in the order answered: each of the task's answers,
    then the ``between`` answers for the other tasks after it."""
    every = []
    for k, count in enumerate(task_counts):
        every += [count, *between_counts[k * between:(k + 1) * between]]
    return every


DRAWERS = {"habits": habits_figures, "timesteps": timesteps_figure, "lr": lr_figure,
           "ablation": ablation_figures, "replications": replications_figure,
           "ways": ways_figure}


def draw(name: str, data: dict, out) -> list[Path]:
    """The PNGs of experiment ``name`` from its result dict, into folder ``out``."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    return DRAWERS[name](data, out)


__all__ = ["draw", "habits_figures", "timesteps_figure", "lr_figure", "ablation_figures",
           "replications_figure", "fusion_figure", "claims_figure", "ways_figure"]
