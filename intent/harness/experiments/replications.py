"""The replications' arithmetic: per-seed means, their spread, paired differences, claims.

One seed's 10 test records per group are a small sample, so the replications regenerate the
simulated subjects with other seeds and compare the methods *paired per seed* (the same
subjects, records and tie-breaking seed for every method of a seed). Everything here works
on the per-seed entries that :func:`seed_entry` makes from the measured counts:

    {"seed": s, "single": {method: {"test", "training"}}, "multi": {...},
     "steps": {kind: {method: {"5", "15", "50", "full"}}}, "expected": {...}}

``test`` is the mean over the stream's test records after full training, ``training`` the
mean lived interaction, ``steps`` the first subject's test means after each training length
(initial learning, the paper's Fig. 9 setting), ``expected`` the same in expectation under
the oracle's distribution (no test-record noise; the mean over the groups of
:func:`intent.harness.experiments.protocol.expected`).
"""
from __future__ import annotations

import math
from typing import Mapping, Sequence

from intent.harness.experiments.measure import KINDS, Measured
from intent.harness.experiments.protocol import summary

#: The fusion claims' thresholds: E3 at least 10 % below E2 after the first training
#: length, and within 3 % of the oracle after full training.
EARLY_GAIN = 0.10
ORACLE_TOLERANCE = 0.03
#: How many seeds out of the replications a per-seed claim must hold on (9 of 10).
MOST = 0.9
#: The issue's claims are about "10 replications": a longer run is also judged as its
#: consecutive sets of this many seeds (:func:`set_verdicts`).
SET_SIZE = 10
#: What names a comparison or claim made in expectation under the truth.
EXPECTED = ", expected under the truth"


def _mean(values) -> float | None:
    return summary(values)["mean"]


def seed_entry(seed: int, measured: Mapping[str, Measured]) -> dict:
    """The per-seed means of every measured variant (module docstring)."""
    entry: dict = {"seed": seed, "steps": {}, "expected": {}}
    for kind in KINDS:
        entry[kind] = {name: {"test": _mean(m.test[kind]), "training": _mean(m.lived[kind])}
                       for name, m in measured.items()}
        entry["steps"][kind] = {name: {label: _mean(v) for label, v in m.steps[0][kind].items()}
                                for name, m in measured.items() if m.steps}
        entry["expected"][kind] = {
            name: {label: _mean(v) for label, v in m.expected[0][kind].items()}
            for name, m in measured.items() if m.expected}
    return entry


def paired(per_seed: Sequence[dict], kind: str, a: str, b: str, what: str = "training",
           length: str | None = None, source: str = "steps") -> dict:
    """``a − b`` per seed: summary of the differences, seeds where a is lower / equal.

    ``what``: ``"test"`` or ``"training"``; with ``length`` the first subject's test after
    that training length instead, measured (``source="steps"``) or in expectation under
    the truth (``source="expected"``).
    """
    def value(entry, name):
        if length is not None:
            return entry[source][kind][name][length]
        return entry[kind][name][what]

    diffs = [value(e, a) - value(e, b) for e in per_seed
             if value(e, a) is not None and value(e, b) is not None]
    return {**summary(diffs), "lower": sum(d < -1e-12 for d in diffs),
            "equal": sum(abs(d) <= 1e-12 for d in diffs), "seeds": len(diffs)}


def best_other(per_seed: Sequence[dict], kind: str, base: str = "E2") -> str | None:
    """The ``base[x]`` variant with the fewest lived interactions on average (None if none)."""
    names = [n for n in per_seed[0][kind] if n.startswith(f"{base}[")]
    means = {n: _mean(e[kind][n]["training"] for e in per_seed) for n in names}
    means = {n: m for n, m in means.items() if m is not None}
    return min(means, key=means.get) if means else None


def fusion_claims(per_seed: Sequence[dict], kind: str, lengths: Sequence[str]) -> list[dict]:
    """The fusion claims per seed: E3 against E2 at every training length, lived against
    E2 and E2 with the best other learner, the early gain, the oracle bound."""
    n = len(per_seed)
    out = []

    def claim(text, holds, of=n, need=None):
        out.append({"claim": text, "holds": holds, "of": of,
                    "needed": need if need is not None else of})

    def at(e, name, length, source="steps"):
        return e[source][kind][name][length]

    def every_length(source="steps", suffix=""):
        for length in lengths:
            claim(f"E3 <= E2 after {length}{suffix}",
                  sum(at(e, "E3", length, source) <= at(e, "E2", length, source) + 1e-12
                      for e in per_seed))

    def early_gain(source="steps", suffix=""):
        first = lengths[0]
        claim(f"E3 <= {1 - EARLY_GAIN:.2f} * E2 after {first}{suffix}",
              sum(at(e, "E3", first, source) <= (1 - EARLY_GAIN) * at(e, "E2", first, source)
                  + 1e-12 for e in per_seed))

    every_length()
    claim("E3 <= E2 after full training (all subjects)",
          sum(e[kind]["E3"]["test"] <= e[kind]["E2"]["test"] + 1e-12 for e in per_seed))
    need = math.ceil(MOST * n - 1e-9)
    claim("E3 lived < E2 lived",
          sum(e[kind]["E3"]["training"] < e[kind]["E2"]["training"] - 1e-12
              for e in per_seed), need=need)
    best = best_other(per_seed, kind)
    if best is not None:
        claim(f"E3 lived < {best} lived",
              sum(e[kind]["E3"]["training"] < e[kind][best]["training"] - 1e-12
                  for e in per_seed), need=need)
        twin = "E3" + best[2:]
        if twin in per_seed[0][kind]:
            claim(f"{twin} lived < {best} lived",
                  sum(e[kind][twin]["training"] < e[kind][best]["training"] - 1e-12
                      for e in per_seed), need=need)
    early_gain()
    claim(f"E3 <= {1 + ORACLE_TOLERANCE:.2f} * oracle after full training",
          sum(e[kind]["E3"]["test"] <= (1 + ORACLE_TOLERANCE) * e[kind]["oracle"]["test"]
              + 1e-12 for e in per_seed))
    every_length("expected", EXPECTED)
    early_gain("expected", EXPECTED)
    return out


def set_verdicts(per_seed: Sequence[dict], kind: str, lengths: Sequence[str],
                 size: int = SET_SIZE, method: str = "E3") -> dict:
    """The fusion claims judged on each consecutive set of ``size`` seeds, as the issue words
    them: no more test interactions than E2 at every training length (the set's means),
    fewer lived interactions than E2 and than E2 with the set's best other learner on at
    least 9 of 10 seeds, at least 10 % fewer than E2 after the first length (the set's
    means), within 3 % of the oracle after full training (the set's means, all subjects).
    Seeds beyond the last whole set are not judged. ``method``: whose claims (``"oracle"``:
    what the truth itself meets, the most any learner can be asked).

    ``{"size", "of": sets, "held": {claim: sets}, "all": sets holding every claim,
    "sets": [{"seeds": [first, last], "best_other", "holds": {claim: bool}}]}``.
    """
    def mean(values):
        return math.fsum(values) / len(values)

    first = lengths[0]
    names = (f"{method} <= E2 at every length", f"{method} lived < E2 lived",
             f"{method} lived < the best other E2 lived",
             f"{method} <= {1 - EARLY_GAIN:.2f} * E2 after {first}",
             f"{method} <= {1 + ORACLE_TOLERANCE:.2f} * oracle after full training")
    need = math.ceil(MOST * size - 1e-9)
    sets = []
    for start in range(0, len(per_seed) - size + 1, size):
        block = per_seed[start:start + size]
        step = {m: {length: mean([e["steps"][kind][m][length] for e in block])
                    for length in lengths} for m in (method, "E2")}
        test = {m: mean([e[kind][m]["test"] for e in block]) for m in (method, "oracle")}
        best = best_other(block, kind)

        def fewer_lived(rival):
            return rival is not None and paired(block, kind, method, rival)["lower"] >= need

        verdict = (all(step[method][length] <= step["E2"][length] + 1e-12 for length in lengths),
                   fewer_lived("E2"), fewer_lived(best),
                   step[method][first] <= (1 - EARLY_GAIN) * step["E2"][first] + 1e-12,
                   test[method] <= (1 + ORACLE_TOLERANCE) * test["oracle"] + 1e-12)
        sets.append({"seeds": [block[0]["seed"], block[-1]["seed"]], "best_other": best,
                     "holds": dict(zip(names, verdict))})
    return {"size": size, "of": len(sets),
            "held": {name: sum(s["holds"][name] for s in sets) for name in names},
            "all": sum(all(s["holds"].values()) for s in sets), "sets": sets}


def set_rows(sets: Mapping) -> list[tuple[str, dict[str, int]]]:
    """The verdicts of :func:`set_verdicts` per method (``{method: verdicts}``, a kind's
    ``fusion.sets``) as rows: each claim's wording without the method, and {method: how
    many sets meet it}."""
    first, *_ = sets
    rows = []
    for name in sets[first]["held"]:
        claim = name[len(first) + 1:]
        rows.append((claim, {m: judged["held"][f"{m} {claim}"] for m, judged in sets.items()}))
    return rows


def aggregate(per_seed: Sequence[dict], lengths: Sequence[str]) -> dict:
    """Per kind: each method's spread over seeds, paired differences, claim counts."""
    result = {}
    for kind in KINDS:
        methods = list(per_seed[0][kind])
        agg = {}
        for name in methods:
            agg[name] = {"test": summary(e[kind][name]["test"] for e in per_seed
                                         if e[kind][name]["test"] is not None),
                         "training": summary(e[kind][name]["training"] for e in per_seed
                                             if e[kind][name]["training"] is not None)}
            if "[" in name:                       # paired against its plain method
                plain = name.split("[")[0]
                agg[name]["vs_plain"] = {"test": paired(per_seed, kind, name, plain, "test"),
                                         "training": paired(per_seed, kind, name, plain)}
        claims = {
            "E3 <= 1.10 * E2": sum(e[kind]["E3"]["test"] <= 1.10 * e[kind]["E2"]["test"]
                                   for e in per_seed),
            "E3 < E1": sum(e[kind]["E3"]["test"] < e[kind]["E1"]["test"] for e in per_seed),
            "E2 <= 1.15 * oracle": sum(e[kind]["E2"]["test"]
                                       <= 1.15 * e[kind]["oracle"]["test"]
                                       for e in per_seed),
            "E3 < E2": sum(e[kind]["E3"]["test"] < e[kind]["E2"]["test"] for e in per_seed),
        }
        steps, expected = ({name: {label: summary(e[source][kind][name][label]
                                                  for e in per_seed)
                                   for label in lengths}
                            for name in per_seed[0][source].get(kind, {})}
                           for source in ("steps", "expected"))
        numeric = [label for label in lengths if label.isdigit()]
        if numeric and per_seed[0][kind]["E2"]["test"] is not None:
            first, last = numeric[0], numeric[-1]
            claims[f"E2 after {last} < after {first} steps"] = sum(
                e["steps"][kind]["E2"][last] < e["steps"][kind]["E2"][first]
                for e in per_seed)
            claims[f"E2 after {last} <= after {first} steps"] = sum(
                e["steps"][kind]["E2"][last] <= e["steps"][kind]["E2"][first]
                for e in per_seed)
        fusion = {}
        if per_seed[0][kind]["E3"]["test"] is not None:
            fusion = {
                "claims": fusion_claims(per_seed, kind, lengths),
                "best_other": best_other(per_seed, kind),
                "E3 - E2": {"lived": paired(per_seed, kind, "E3", "E2"),
                            "full": paired(per_seed, kind, "E3", "E2", "test"),
                            **{label: paired(per_seed, kind, "E3", "E2", length=label)
                               for label in lengths}},
                f"E3 - E2{EXPECTED}": {
                    label: paired(per_seed, kind, "E3", "E2", length=label, source="expected")
                    for label in lengths},
            }
            best = fusion["best_other"]
            if best is not None:
                fusion[f"E3 - {best}"] = {"lived": paired(per_seed, kind, "E3", best),
                                          "full": paired(per_seed, kind, "E3", best, "test")}
            fusion["E3 - oracle"] = {"full": paired(per_seed, kind, "E3", "oracle", "test")}
            fusion["sets"] = {m: set_verdicts(per_seed, kind, lengths, method=m)
                              for m in ("E3", "oracle")}
        result[kind] = {"methods": agg, "claims_hold": claims, "n_seeds": len(per_seed),
                        "steps": steps, "expected": expected, "fusion": fusion}
    return result


__all__ = ["EARLY_GAIN", "ORACLE_TOLERANCE", "EXPECTED", "SET_SIZE", "seed_entry", "paired",
           "best_other", "fusion_claims", "set_verdicts", "set_rows", "aggregate"]
