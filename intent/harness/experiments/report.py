"""One Markdown report: our numbers beside the paper's (SPEC §6.3), and the reproduction's checks.

Written from the result dicts of ``intent experiment all``; every number in it comes from
those dicts, the paper's from :data:`PAPER_TABLE_12`. The commentary states each difference
from the paper plainly; the reasons are discussed in ``docs/experiments.md``.
"""
from __future__ import annotations

from pathlib import Path

from intent.harness.experiments.replications import (EARLY_GAIN, EXPECTED, ORACLE_TOLERANCE,
                                                      set_rows)
from intent.reasoning.policy import DEFAULT_MODE, MECHANISMS

#: Paper Table 12 (SPEC §6.3's reconstruction): mean interactions after full training.
PAPER_TABLE_12 = {
    "single": {"E1": 3.225, "E2": 1.775, "E3": 1.525},
    "multi": {"E1": 4.733, "E2": 1.350, "E3": 1.350},
}
#: The reproduction's acceptance thresholds: E3 within 10 % of E2, E2 within 15 % of the oracle.
E3_VS_E2_TOLERANCE = 0.10
E2_VS_ORACLE_TOLERANCE = 0.15

ROWS = ("E1", "E2", "E3", "E3[changepoint]", "E3[point]", "oracle", "random", "frequency")
DESCRIPTIONS = {"E1": "OA only, no learning", "E2": "OT only (Eq. 2 habits)",
                "E3": "OT + OA + D-S, the {policy} policy on the {learner} learner (ours)",
                "E3[changepoint]": "OT + OA + D-S, the {policy} policy on the changepoint "
                                   "learner",
                "E3[point]": "OT + OA + D-S, the paper's fixed intervals on Eq. 2",
                "oracle": "true distribution (bound)",
                "random": "random order", "frequency": "plain frequency counts"}


def _ms(entry) -> str:
    if not entry or entry.get("mean") is None:
        return "–"
    return f"{entry['mean']:.3f} ± {entry['std']:.3f}"


def _pct(a, b) -> str:
    if a is None or b in (None, 0):
        return "–"
    return f"{100 * (a - b) / b:+.1f} %"


def _mean(d, kind, method):
    entry = d.get(kind, {}).get(method)
    return None if not entry else entry.get("mean")


def checks(results: dict) -> list[tuple[str, bool | None, str]]:
    """The reproduction's claims on this run: (claim, holds (None: not measurable), numbers)."""
    ab, ts = results["ablation"], results["timesteps"]
    out = []
    for kind, label in (("single", "single objects"), ("multi", "multi-object groups")):
        e1, e2, e3 = (_mean(ab, kind, m) for m in ("E1", "E2", "E3"))
        oracle = _mean(ab, kind, "oracle")
        if None in (e1, e2, e3, oracle):
            for claim in ("E3 ≤ E2 + 10 %", "E3 < E1", "E2 ≤ oracle + 15 %"):
                out.append((f"{claim} ({label})", None, "no records of this kind"))
            continue
        out.append((f"E3 no worse than E2 by more than 10 % ({label})",
                    e3 <= e2 * (1 + E3_VS_E2_TOLERANCE),
                    f"E3 {e3:.3f} vs E2 {e2:.3f} ({_pct(e3, e2)})"))
        out.append((f"E3 better than E1 ({label})", e3 < e1,
                    f"E3 {e3:.3f} vs E1 {e1:.3f} ({_pct(e3, e1)})"))
        out.append((f"E2 within 15 % of the oracle after full training ({label})",
                    e2 <= oracle * (1 + E2_VS_ORACLE_TOLERANCE),
                    f"E2 {e2:.3f} vs oracle {oracle:.3f} ({_pct(e2, oracle)})"))
    steps = [str(s) for s in ts["steps"]]
    for kind, label in (("all", "all groups pooled"), ("single", "single objects"),
                        ("multi", "multi-object groups")):
        e2 = ts.get(kind, {}).get("E2", {})
        first, last = e2.get(steps[0], {}).get("mean"), e2.get(steps[-1], {}).get("mean")
        if first is None or last is None:
            out.append((f"fewer interactions after {steps[-1]} steps than after {steps[0]} "
                        f"({label})", None, "no records of this kind"))
            continue
        out.append((f"E2: fewer interactions after {steps[-1]} training steps than after "
                    f"{steps[0]} ({label})", last < first,
                    f"{last:.3f} after {steps[-1]} vs {first:.3f} after {steps[0]}"))
    out += fusion_checks(results)
    return out


def fusion_checks(results: dict) -> list[tuple[str, bool | None, str]]:
    """The fusion claims on this run: E3 against E2 after every training length (initial
    learning of the first subject) and after full training (all subjects), lived against E2
    and E2 with the best other learner, the early gain, the oracle bound."""
    ab, ts = results["ablation"], results["timesteps"]
    labels = ts.get("lengths", [str(s) for s in ts["steps"]])
    out = []
    for kind, label in (("single", "single objects"), ("multi", "multi-object groups")):
        if _mean(ab, kind, "E3") is None:
            continue
        for length in labels:
            e2 = ts[kind]["E2"][length]["mean"]
            e3 = ts[kind]["E3"][length]["mean"]
            when = "full training" if length == "full" else f"{length} training steps"
            out.append((f"E3 no more than E2 after {when} ({label}, {ts['subject']})",
                        e3 <= e2 + 1e-12,
                        f"E3 {e3:.3f} vs E2 {e2:.3f} ({_pct(e3, e2)})"))
        e2, e3 = _mean(ab, kind, "E2"), _mean(ab, kind, "E3")
        out.append((f"E3 no more than E2 after full training, all subjects ({label})",
                    e3 <= e2 + 1e-12, f"E3 {e3:.3f} vs E2 {e2:.3f} ({_pct(e3, e2)})"))
        lived = {m: v["training"]["mean"] for m, v in ab[kind].items()
                 if m.startswith("E2[") and v["training"]["mean"] is not None}
        l3, l2 = ab[kind]["E3"]["training"]["mean"], ab[kind]["E2"]["training"]["mean"]
        out.append((f"E3 fewer lived interactions than E2 ({label})", l3 < l2 - 1e-12,
                    f"E3 {l3:.3f} vs E2 {l2:.3f} ({_pct(l3, l2)})"))
        if lived:
            best = min(lived, key=lived.get)
            out.append((f"E3 fewer lived interactions than {best}, the best other learner "
                        f"({label})", l3 < lived[best] - 1e-12,
                        f"E3 {l3:.3f} vs {best} {lived[best]:.3f} "
                        f"({_pct(l3, lived[best])})"))
        first = labels[0]
        c2, c3 = ts[kind]["E2"][first]["mean"], ts[kind]["E3"][first]["mean"]
        out.append((f"E3 at least {100 * EARLY_GAIN:.0f} % fewer than E2 after {first} "
                    f"training steps ({label})", c3 <= (1 - EARLY_GAIN) * c2 + 1e-12,
                    f"E3 {c3:.3f} vs E2 {c2:.3f} ({_pct(c3, c2)})"))
        oracle = _mean(ab, kind, "oracle")
        out.append((f"E3 within {100 * ORACLE_TOLERANCE:.0f} % of the oracle after full "
                    f"training ({label})", e3 <= (1 + ORACLE_TOLERANCE) * oracle + 1e-12,
                    f"E3 {e3:.3f} vs oracle {oracle:.3f} ({_pct(e3, oracle)})"))
    return out


def render(results: dict, settings: dict) -> str:
    ab, ts, lr = results["ablation"], results["timesteps"], results["lr"]
    policy = settings.get("policy", DEFAULT_MODE)
    lines = ["# Reproduction of the paper's experiments (SPEC §6)", "",
             "Generated by `intent experiment all`; every number below is from this run's "
             "JSON files beside this report. Method and data: `docs/experiments.md`.", "",
             f"Settings: records = {settings['records']}; stream (habit switching order) = "
             f"{' → '.join(settings['subjects'])}; seed {settings['seed']}; "
             f"{settings['rounds']} rounds; last {settings['test_size']} records per group "
             f"test; Eq. 2 with α = {settings['alpha']}, w_i = 1/(i+1), i = 1 "
             f"{'the most recent' if settings['order'] == 'recent-first' else 'the oldest'} "
             "feedback, initial p = 0.1.", "",
             f"E3 is the fused ranking under the `{policy}` evidence policy"
             f"{' (the default)' if policy == DEFAULT_MODE else ''}, which {MECHANISMS[policy]} "
             f"(`docs/ds.md`), on the `{settings.get('learner', 'eq2')}` habit "
             "learner (a new profile's, `docs/habits.md`); E3[x] is the same fusion on the "
             "habit learner x, E3[point] the paper's fixed-interval fusion on Eq. 2.",
             "", "## Ablation after full training (paper Table 12, Fig. 13)", "",
             "Mean ± std of the interactions per test record, pooled over the stream's "
             "subjects (each after its own full training); *lived*: the mean interactions "
             "of the training records as the user lived them (habit switches included).", "",
             "| method | what | ours, single | paper, single | ours, multi | paper, multi "
             "| lived, single | lived, multi |",
             "|---|---|---|---|---|---|---|---|"]
    for m in ROWS:
        if m not in ab["single"]:
            continue
        ps, pm = PAPER_TABLE_12["single"].get(m), PAPER_TABLE_12["multi"].get(m)
        what = DESCRIPTIONS[m].format(policy=policy,
                                      learner=settings.get("learner", "eq2"))
        lines.append(f"| {m} | {what} | {_ms(ab['single'][m])} | "
                     f"{'–' if ps is None else ps} | {_ms(ab['multi'].get(m))} | "
                     f"{'–' if pm is None else pm} | "
                     f"{_ms(ab['single'][m].get('training'))} | "
                     f"{_ms(ab['multi'].get(m, {}).get('training'))} |")
    lines += ["", "| ratio | ours, single | paper, single | ours, multi | paper, multi |",
              "|---|---|---|---|---|"]
    for a, b in (("E3", "E2"), ("E3[point]", "E2"), ("E3", "E1"), ("E2", "oracle"),
                 ("E3", "oracle")):
        if a not in ab["single"]:
            continue
        ours = [_pct(_mean(ab, k, a), _mean(ab, k, b)) for k in ("single", "multi")]
        pa = "E3" if a == "E3[point]" else a   # the paper's E3 is its fixed-interval fusion
        paper = [_pct(PAPER_TABLE_12[k].get(pa), PAPER_TABLE_12[k].get(b))
                 for k in ("single", "multi")]
        lines.append(f"| {a} vs {b} | {ours[0]} | {paper[0]} | {ours[1]} | {paper[1]} |")
    lines += ["", f"Oracle distribution: {ab['single'].get('oracle', {}).get('source', '–')}.",
              "", "### Per subject", ""]
    shown = [m for m in ("E1", "E2", "E3", "E3[point]", "oracle") if m in ab["single"]]
    lines += ["| subject | kind | " + " | ".join(shown) + " |",
              "|---|---|" + "---|" * len(shown)]
    for kind in ("single", "multi"):
        subjects = ab[kind].get("E1", {}).get("per_subject", {})
        for s in subjects:
            cells = [_ms(ab[kind][m]["per_subject"].get(s)) for m in shown]
            lines.append(f"| {s} | {kind} | " + " | ".join(cells) + " |")
    titles = {"E1": "E1 (Fig. 11)", "E3": "E3 (Fig. 12)"}
    lines += ["", "### Per group (Figs. 11 and 12)", "",
              "| group | " + " | ".join(titles.get(m, m) for m in shown) + " |",
              "|---|" + "---|" * len(shown)]
    for kind in ("single", "multi"):
        for g in ab[kind].get("E1", {}).get("per_group", {}):
            cells = [_ms(ab[kind][m]["per_group"].get(g)) for m in shown]
            lines.append(f"| {g} | " + " | ".join(cells) + " |")

    variants = [k for k in ab["single"] if "[" in k]
    lines += ["", "## Habit learners and evidence policies side by side", "",
              "E2 runs on Eq. 2 (the paper's), E3 on the default learner; the other "
              "learners and the other evidence policies of E3 are named in brackets. Same "
              "records, same protocol, same seeds.", "",
              "| method | single | multi | lived, single | lived, multi |",
              "|---|---|---|---|---|"]
    for m in ["E2", "E3", *variants, "oracle"]:
        if m in ab["single"]:
            lines.append(f"| {m} | {_ms(ab['single'][m])} | {_ms(ab['multi'].get(m))} | "
                         f"{_ms(ab['single'][m].get('training'))} | "
                         f"{_ms(ab['multi'].get(m, {}).get('training'))} |")

    steps = ts.get("lengths", [str(s) for s in ts["steps"]])
    lines += ["", f"## Interactions after {', '.join(steps)} training steps (Fig. 9)", "",
              f"Initial habit learning of {ts['subject']}, test records predicted "
              f"{ts['rounds']} times (full: after all of the group's training records).", "",
              "| method | kind | " + " | ".join(f"after {s}" for s in steps) + " |",
              "|---|---|" + "---|" * len(steps)]
    for kind in ("single", "multi", "all"):
        for m, by_step in ts.get(kind, {}).items():
            lines.append(f"| {m} | {kind} | "
                         + " | ".join(_ms(by_step.get(s)) for s in steps) + " |")
    if ts.get("expected"):
        lines += ["", "In expectation under the oracle's distribution (each task weighted by "
                  "its true probability, ties by their mean; the mean over the groups):", "",
                  "| method | kind | " + " | ".join(f"after {s}" for s in steps) + " |",
                  "|---|---|" + "---|" * len(steps)]
        for kind in ("single", "multi"):
            for m, by_step in ts["expected"][kind].items():
                lines.append(f"| {m} | {kind} | " + " | ".join(
                    "–" if by_step.get(s) is None else f"{by_step[s]:.3f}" for s in steps)
                    + " |")

    lines += _lr_section(lr)
    lines += replications_section(results.get("replications"))
    lines += ["", "## The reproduction's checks on this run", ""]
    for claim, ok, numbers in checks(results):
        mark = "n/a" if ok is None else ("holds" if ok else "**does not hold**")
        lines.append(f"- {claim}: {mark} — {numbers}")
    lines += ["", "## How this compares with the paper", ""]
    lines += commentary(results, policy)
    lines += ["", "Figures: `fig7_habits_single.png`, `fig8_habits_multi.png`, "
              "`fig9_timesteps.png`, `fig10_lr.png`, `fig11_action_intent.png`, "
              "`fig12_action_sequence.png`, `fig13_ablation.png`, `fig14_learners.png`, "
              "`fig15_replications.png`, `fig16_fusion_paired.png`.", ""]
    return "\n".join(lines)


def _lr_section(lr: dict) -> list[str]:
    lines = ["", f"## Learning rate (Fig. 10): p({lr['task']}-{lr['group']})", ""]
    if lr.get("skipped"):
        return lines + [f"Skipped: {lr['skipped']}."]
    lines += ["p at the end of each subject's training, and E2's test interactions after "
              "full training pooled over all groups and subjects.", "",
              "| α | " + " | ".join(f"p after {t['subject']} (true {t['p']:.2f})"
                                    for t in lr["truth"]) + " | E2 interactions |",
              "|---|" + "---|" * (len(lr["truth"]) + 1)]
    ends = [*lr["boundaries"], None]
    for alpha in lr["alphas"]:
        series = lr["p"][str(alpha)]
        cells = [series[-1] if e is None else series[e] for e in ends]
        lines.append(f"| {alpha} | " + " | ".join("–" if c is None else f"{c:.3f}"
                                                  for c in cells)
                     + f" | {_ms(lr['E2_after_training'][str(alpha)])} |")
    return lines


def _pm(entry, digits: int = 3) -> str:
    if not entry or entry.get("mean") is None:
        return "–"
    return f"{entry['mean']:+.{digits}f} ± {entry['std']:.{digits}f}"


def replications_section(rep: dict | None) -> list[str]:
    """The ablation, learners and policies over regenerated subjects, paired per seed."""
    if not rep or not rep.get("seeds"):
        return []
    seeds = rep["seeds"]
    n = len(seeds)
    lines = ["", f"## Replications over {n} seeds of the simulated subjects", "",
             f"Seeds {seeds[0]}–{seeds[-1]} (the evidence policy's settings and the default "
             "learner were chosen on the development seeds 100–119 and 600–699; the committed "
             "figure sets' seeds were declared before they were run, `docs/experiments.md`). "
             "Each cell is the mean ± sd over seeds "
             "of the per-seed mean interactions: test records after full training, and the "
             "training records as the user lived them.", "",
             "| method | single, test | single, lived | multi, test | multi, lived |",
             "|---|---|---|---|---|"]
    for m in rep["single"]["methods"]:
        cells = []
        for kind in ("single", "multi"):
            e = rep[kind]["methods"].get(m, {})
            cells += [_ms(e.get("test")), _ms(e.get("training"))]
        lines.append(f"| {m} | " + " | ".join(cells) + " |")
    steps = list(next(iter(rep["single"].get("steps", {}).values()), {}))
    tables = (("steps", "Initial learning (the first subject) over the seeds: test "
               f"interactions after {', '.join(steps)} training steps (mean ± sd over seeds)."),
              ("expected", "The same in expectation under the oracle's distribution (each "
               "task weighted by its true probability, ties by their mean: the test without "
               "the noise of its 10 records per group; mean ± sd over seeds)."))
    for source, text in tables:
        if not steps or not rep["single"].get(source):
            continue
        lines += ["", text, "",
                  "| method | kind | " + " | ".join(f"after {s}" for s in steps) + " |",
                  "|---|---|" + "---|" * len(steps)]
        for kind in ("single", "multi"):
            for m, by_step in rep[kind][source].items():
                if m in ("E1", "random"):
                    continue
                lines.append(f"| {m} | {kind} | "
                             + " | ".join(_ms(by_step[s]) for s in steps) + " |")
    lines += _fusion_section(rep, steps, n)
    lines += ["", "Paired against the plain method (E2 on Eq. 2; E3 on the default learner "
              "and policy; negative = fewer interactions; lower = seeds where the variant needed "
              "fewer):", "",
              "| variant | kind | Δ test | test lower | Δ lived | lived lower |",
              "|---|---|---|---|---|---|"]
    for kind in ("single", "multi"):
        for m, e in rep[kind]["methods"].items():
            vs = e.get("vs_plain")
            if vs:
                lines.append(f"| {m} | {kind} | {_pm(vs['test'])} | {vs['test']['lower']}/{n} | "
                             f"{_pm(vs['training'])} | {vs['training']['lower']}/{n} |")
    lines += ["", "How often the reproduction's claims hold over the seeds:", "",
              "| claim | single | multi |", "|---|---|---|"]
    for claim in rep["single"]["claims_hold"]:
        lines.append(f"| {claim} | {rep['single']['claims_hold'][claim]}/{n} | "
                     f"{rep['multi']['claims_hold'].get(claim, '–')}/{n} |")
    return lines


def _claim_cell(c: dict | None) -> str:
    if c is None:
        return "–"
    verdict = "holds" if c["holds"] >= c["needed"] else f"needs {c['needed']}"
    return f"{c['holds']}/{c['of']} ({verdict})"


def _fusion_section(rep: dict, steps: list[str], n: int) -> list[str]:
    """E3 paired against E2, E2 with the best other learner and the oracle, per seed."""
    if not rep["single"].get("fusion"):
        return []
    lines = ["", "### The fusion against habits alone, paired per seed", "",
             "Differences per seed, mean ± sd over seeds (negative: E3 needs fewer "
             "interactions); *lower*: seeds where E3 needed fewer, *equal*: as many.", "",
             "| comparison | kind | what | Δ | lower | equal |", "|---|---|---|---|---|---|"]
    for kind in ("single", "multi"):
        fusion = rep[kind]["fusion"]
        if not fusion:
            continue
        for name, rows in fusion.items():
            if not isinstance(rows, dict) or " - " not in name:
                continue
            for what, d in rows.items():
                label = {"lived": "lived", "full": "test after full training"}.get(
                    what, f"test after {what} (first subject)")
                if name.endswith(EXPECTED):
                    label = f"after {what} (first subject)"
                lines.append(f"| {name} | {kind} | {label} | {_pm(d)} | {d['lower']}/{n} | "
                             f"{d['equal']}/{n} |")
    lines += ["", "| fusion claim | single | multi |", "|---|---|---|"]
    single = {c["claim"]: c for c in rep["single"]["fusion"]["claims"]}
    multi = {c["claim"]: c for c in (rep["multi"]["fusion"] or {}).get("claims", [])}
    for text in dict.fromkeys([*single, *multi]):
        cells = [_claim_cell(table.get(text)) for table in (single, multi)]
        lines.append(f"| {text} | " + " | ".join(cells) + " |")
    return lines + sets_section(rep)


def sets_section(rep: dict) -> list[str]:
    """How many sets of ten consecutive seeds meet each fusion claim, for E3 and for the
    oracle in its place (``fusion.sets``); nothing for a run shorter than one set."""
    judged = {kind: (rep[kind].get("fusion") or {}).get("sets") for kind in ("single", "multi")}
    if not judged["single"] or not judged["single"]["E3"]["of"]:
        return []
    of, size = judged["single"]["E3"]["of"], judged["single"]["E3"]["size"]
    sets = "the one set" if of == 1 else f"each of the {of} sets"
    lines = ["", f"The fusion claims judged on {sets} of {size} consecutive "
             "seeds (every length and the early gain on the set's means, the lived claims on "
             "9 of 10 seeds): how many sets meet each, for E3 and for the oracle in its place "
             "(what the truth itself meets).", "",
             "| claim | E3, single | oracle, single | E3, multi | oracle, multi |",
             "|---|---|---|---|---|"]
    methods = ("E3", "oracle")
    rows = {kind: dict(set_rows(judged[kind])) if judged[kind] else {}
            for kind in ("single", "multi")}
    for claim, _ in set_rows(judged["single"]):
        cells = [f"{rows[kind][claim][m]}/{of}" if rows[kind] else "–"
                 for kind in ("single", "multi") for m in methods]
        lines.append(f"| … {claim} | " + " | ".join(cells) + " |")
    lines.append("| every claim | " + " | ".join(
        f"{judged[kind][m]['all']}/{of}" if judged[kind] else "–"
        for kind in ("single", "multi") for m in methods) + " |")
    return lines


def _order(means: dict) -> str:
    """``"E2 = E3 < E1"``: methods by mean, fewest interactions first (3 decimals)."""
    names = sorted(means, key=lambda m: (round(means[m], 3), m))
    text = names[0]
    for prev, name in zip(names, names[1:]):
        text += (" = " if round(means[prev], 3) == round(means[name], 3) else " < ") + name
    return text


def commentary(results: dict, policy: str = DEFAULT_MODE) -> list[str]:
    """Plain statements of where our numbers agree with the paper's and where not;
    ``policy``: E3's evidence policy in this run."""
    ab = results["ablation"]
    out = []
    for kind, label in (("single", "single objects"), ("multi", "multi-object groups")):
        e1, e2, e3 = (_mean(ab, kind, m) for m in ("E1", "E2", "E3"))
        if None in (e1, e2, e3):
            continue
        p = PAPER_TABLE_12[kind]
        ours = {m: _mean(ab, kind, m) for m in ("E1", "E2", "E3")}
        order_ours, order_paper = _order(ours), _order(p)
        same = order_ours == order_paper
        out.append(f"- {label}: our order (fewest interactions first) is "
                   f"{order_ours}; the paper's is {order_paper} — "
                   f"{'the same' if same else 'different'}. E3 vs E2: ours "
                   f"{_pct(e3, e2)}, paper {_pct(p['E3'], p['E2'])}; E3 vs E1: ours "
                   f"{_pct(e3, e1)}, paper {_pct(p['E3'], p['E1'])}.")
    ts = results.get("timesteps", {})
    first = str(ts["steps"][0]) if ts.get("steps") else None
    for kind, label in (("single", "single objects"), ("multi", "multi-object groups")):
        e2, e3, paper = (_mean(ab, kind, m) for m in ("E2", "E3", "E3[point]"))
        if None in (e2, e3):
            continue
        early = ts.get(kind, {})
        c2 = early.get("E2", {}).get(first, {}).get("mean") if first else None
        c3 = early.get("E3", {}).get(first, {}).get("mean") if first else None
        cold = ""
        if c2 is not None and c3 is not None:
            cold = (f" After {first} training steps, while the habits are still uncertain, "
                    f"E3 vs E2 is {_pct(c3, c2)} ({c3:.3f} vs {c2:.3f})")
            cold += (": there the affordances order the tasks the user has not shown yet."
                     if c3 < c2 else ".")
        if paper is not None and paper > e2:
            out.append(f"- The paper's fixed-interval fusion trails E2 after full training "
                       f"({label}, E3[point] {_pct(paper, e2)}): with its rules (Pl = 1) it "
                       f"{MECHANISMS['point']}, which can "
                       "only pull the order away from the user's own frequencies once they "
                       "are learned (`docs/experiments.md` has the cases).")
        if e3 > e2:
            out.append(f"- E3 trails E2 after full training ({label}, {_pct(e3, e2)})." + cold)
        else:
            out.append(f"- E3 after full training ({label}): {_pct(e3, e2)} against E2. The "
                       f"{policy} policy {MECHANISMS[policy]}." + cold)
    oracle = _mean(ab, "single", "oracle")
    e2 = _mean(ab, "single", "E2")
    if oracle is not None and e2 is not None:
        out.append(f"- Our E2 is {_pct(e2, oracle)} from the oracle bound for single "
                   "objects, which caps what any fusion can gain after full training; the "
                   "paper's −14 % for E3 implies an E2 further from the bound, or habits "
                   "that agreed with its affordance factors.")
    variants = {k: v for k, v in ab.get("single", {}).items() if "[" in k and "training" in v}
    base = ab.get("single", {}).get("E2", {}).get("training", {}).get("mean")
    if variants and base is not None:
        best = min(variants, key=lambda k: variants[k]["training"]["mean"])
        out.append(f"- Learners (single objects, interactions lived during training, "
                   f"habit switches included): Eq. 2 {base:.3f}, best variant {best} "
                   f"{variants[best]['training']['mean']:.3f}; see the replications for "
                   "how consistent such differences are over seeds.")
    out.append("- Absolute numbers are not comparable: the paper's subjects are real "
               "people whose records are not public, ours are simulated with the "
               "distributions in `docs/experiments.md`, and E1's count depends on how many "
               "part-actions our rule base affords per object. Orderings and ratios are "
               "the comparison that means something.")
    return out


def write(results: dict, out, settings: dict) -> Path:
    path = Path(out) / "report.md"
    path.write_text(render(results, settings))
    return path


def write_replications(rep: dict, out) -> Path:
    """``replications.md``: a replications run's tables on their own (``intent experiment
    replications``; within ``all`` they are part of ``report.md``)."""
    path = Path(out) / "replications.md"
    heading, *lines = replications_section(rep)[1:]
    path.write_text("\n".join([heading[1:], *lines]) + "\n")     # "## …" becomes "# …"
    return path


__all__ = ["PAPER_TABLE_12", "checks", "render", "commentary", "write", "sets_section",
           "write_replications"]
