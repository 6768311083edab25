"""The evaluation's account: per row and in total (JSON), a Markdown table, a PNG figure.

Per row: trials, successes and their rate, the failures by stage (:mod:`.stages`), the
right part grasped (successes whose sequence is the rule base's for the objects' default
parts: every success is, since a different sequence fails as ``wrong parts``), the mean
proposals until the yes (over trials with a yes), the mean pointings, the mean seconds
per trial, and the first reasons of each failure stage. Rows the arm cannot do are listed
with their reason and no trials.
"""
from __future__ import annotations

import json
from pathlib import Path

from intent.harness.e2e import stages as S

EXAMPLES = 3      # reasons kept per failure stage and row


def _mean(values) -> float | None:
    values = [v for v in values if v is not None]
    return round(sum(values) / len(values), 3) if values else None


def row_summary(row, records: list[dict]) -> dict:
    """One row's figures from its trial records."""
    out = {"objects": list(row.objects), "task": row.task, "kind": row.kind,
           "key": row.key, "source": row.source}
    if row.kind == "cannot":
        out.update(trials=0, successes=0, success_rate=None, reason=row.reason)
        return out
    failures: dict[str, int] = {}
    reasons: dict[str, list[str]] = {}
    for r in records:
        if not r["success"]:
            failures[r["stage"]] = failures.get(r["stage"], 0) + 1
            kept = reasons.setdefault(r["stage"], [])
            if len(kept) < EXAMPLES and r["reason"] not in kept:
                kept.append(r["reason"])
    successes = sum(r["success"] for r in records)
    out.update(
        trials=len(records), successes=successes,
        success_rate=round(successes / len(records), 3) if records else None,
        right_part=sum(bool(r["success"] and r["right_part"]) for r in records),
        failures={s: failures[s] for s in S.stage_order(failures)},
        reasons={s: reasons[s] for s in S.stage_order(reasons)},
        proposals=_mean([r["proposals"] for r in records if r["accepted"] is not None]),
        pointings=_mean([r["pointings"] for r in records]),
        seconds=_mean([r["timing_s"].get("total_s") for r in records]),
        seeds=[r["seed"] for r in records])
    return out


def totals(rows: list[dict], records: list[dict]) -> dict:
    """The evaluation's totals over every trial of every row that ran."""
    ran = [r for r in rows if r["kind"] != "cannot"]
    failures: dict[str, int] = {}
    for r in records:
        if not r["success"]:
            failures[r["stage"]] = failures.get(r["stage"], 0) + 1
    n = len(records)
    successes = sum(r["success"] for r in records)
    timing = {}
    for key in ("world_s", "perception_s", "reasoning_s", "execution_s", "total_s"):
        timing[key] = _mean([r["timing_s"].get(key) for r in records])
    return {"rows": len(rows), "rows_run": len(ran),
            "rows_cannot": len(rows) - len(ran), "trials": n, "successes": successes,
            "success_rate": round(successes / n, 3) if n else None,
            "right_part": sum(bool(r["success"] and r["right_part"]) for r in records),
            "failures": {s: failures[s] for s in S.stage_order(failures)},
            "rows_at_least_0.9": sum(1 for r in ran if (r["success_rate"] or 0) >= 0.9),
            "proposals": _mean([r["proposals"] for r in records if r["accepted"] is not None]),
            "pointings": _mean([r["pointings"] for r in records]),
            "restaged": sum(bool(r.get("restaged")) for r in records),
            "seconds_per_trial": timing}


def markdown(report: dict) -> str:
    """The Markdown table of a report (the rows, then the totals and the rows not run)."""
    t = report["totals"]
    lines = [f"`intent e2e-eval --trials {report['trials']} --seed {report['seed']}"
             f"{' --true-perception' if report.get('true_perception') else ''}`"
             f"{' --rows ' + report['rows_file'] if report.get('rows_file') else ''}: "
             f"{t['successes']} / {t['trials']} trials "
             f"({_pct(t['success_rate'])}), {t['rows_at_least_0.9']} of {t['rows_run']} rows "
             f"≥ 0.90; {t['seconds_per_trial']['total_s']} s per trial; "
             f"{t.get('restaged', 0)} trials staged again (a pointed object more than half "
             f"hidden from the user).", "",
             "| row | kind | success | where it broke | proposals | pointings | s |",
             "|---|---|---|---|---|---|---|"]
    for r in report["rows"]:
        if r["kind"] == "cannot":
            continue
        broke = ", ".join(f"{s} {n}" for s, n in r["failures"].items()) or "—"
        lines.append(f"| {'+'.join(r['objects'])} {r['task']} | {r['kind']} | "
                     f"{r['successes']}/{r['trials']} | {broke} | {_num(r['proposals'])} | "
                     f"{_num(r['pointings'])} | {_num(r['seconds'])} |")
    broke = ", ".join(f"{s} {n}" for s, n in t["failures"].items()) or "—"
    lines.append(f"| **total** | | **{t['successes']}/{t['trials']}** | {broke} | "
                 f"{_num(t['proposals'])} | {_num(t['pointings'])} | "
                 f"{_num(t['seconds_per_trial']['total_s'])} |")
    cannot = [r for r in report["rows"] if r["kind"] == "cannot"]
    if cannot:
        lines += ["", "Rows the arm cannot do (not run):", ""]
        lines += [f"- {'+'.join(r['objects'])} {r['task']}: {r['reason']}" for r in cannot]
    return "\n".join(lines) + "\n"


def _pct(x) -> str:
    return "n/a" if x is None else f"{x:.3f}"


def _num(x) -> str:
    return "—" if x is None else f"{x:.2f}".rstrip("0").rstrip(".")


def figure(report: dict, path: Path) -> None:
    """PNG: rows × (success, failure stages), each cell the share of the row's trials."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    rows = [r for r in report["rows"] if r["kind"] != "cannot"]
    stages = S.stage_order({s for r in rows for s in r["failures"]})
    columns = ["success"] + stages
    grid = np.zeros((len(rows), len(columns)))
    for i, r in enumerate(rows):
        n = max(r["trials"], 1)
        grid[i, 0] = r["successes"] / n
        for j, s in enumerate(stages, start=1):
            grid[i, j] = r["failures"].get(s, 0) / n
    height = max(3.0, 0.22 * len(rows) + 1.6)
    fig, ax = plt.subplots(figsize=(1.1 * len(columns) + 3.2, height))
    ax.imshow(grid, cmap="Blues", vmin=0, vmax=1, aspect="auto")
    ax.set_xticks(range(len(columns)))
    ax.set_xticklabels([c.replace(": ", ":\n") for c in columns], fontsize=7, rotation=0)
    ax.set_yticks(range(len(rows)))
    ax.set_yticklabels([f"{'+'.join(r['objects'])} {r['task']}"
                        + {"second": " (+2nd)", "pair": ""}.get(r["kind"], "")
                        for r in rows], fontsize=7)
    for i, r in enumerate(rows):
        for j in range(len(columns)):
            count = r["successes"] if j == 0 else r["failures"].get(columns[j], 0)
            if count:
                ax.text(j, i, str(count), ha="center", va="center", fontsize=6,
                        color="white" if grid[i, j] > 0.6 else "black")
    t = report["totals"]
    ax.set_title(f"intent e2e-eval --trials {report['trials']} --seed {report['seed']}: "
                 f"{t['successes']}/{t['trials']} trials succeed\n"
                 f"trials per row and where the chain broke", fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def write(report: dict, out: Path) -> list[Path]:
    """``e2e.json``, ``e2e.md`` and ``e2e.png`` in ``out``."""
    out.mkdir(parents=True, exist_ok=True)
    paths = [out / "e2e.json", out / "e2e.md", out / "e2e.png"]
    paths[0].write_text(json.dumps(report, indent=1) + "\n")
    paths[1].write_text(markdown(report))
    figure(report, paths[2])
    return paths


__all__ = ["row_summary", "totals", "markdown", "figure", "write"]
