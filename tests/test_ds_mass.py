"""Mass functions and combination, checked against a brute-force implementation written here,
by hypothesis properties, and on the product frame of binary propositions."""
import itertools
import math
import random
import subprocess
import sys

import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from intent.ds import (EvidenceError, Interval, MassFunction, belief, combine, modus_ponens,
                       pignistic, plausibility)
from intent.errors import IntentError

ELEMENTS = ("a", "b", "c", "d")


# --- an independent brute force: subsets as bit masks over a list of elements ------------

def to_bits(m: MassFunction, elements) -> dict[int, float]:
    index = {x: i for i, x in enumerate(elements)}
    out = {}
    for focal, mass in m.items():
        out[sum(1 << index[x] for x in focal)] = mass
    return out


def bf_belief(bits, a):
    return sum(m for b, m in bits.items() if b & ~a == 0)


def bf_plausibility(bits, a):
    return sum(m for b, m in bits.items() if b & a)


def bf_pignistic(bits, n):
    return [sum(m / bin(b).count("1") for b, m in bits.items() if b >> i & 1) for i in range(n)]


def bf_combine(b1, b2, n, rule):
    joint = [0.0] * (1 << n)
    for x, mx in b1.items():
        for y, my in b2.items():
            joint[x & y] += mx * my
    k = joint[0]
    if rule == "dempster":
        return {s: joint[s] / (1 - k) for s in range(1, 1 << n) if joint[s] > 0}, k
    out = {s: joint[s] for s in range(1, 1 << n) if joint[s] > 0}
    full = (1 << n) - 1
    if k > 0:
        out[full] = out.get(full, 0.0) + k
    return out, k


def random_mass(rng: random.Random, n: int) -> MassFunction:
    elements = ELEMENTS[:n]
    subsets = [s for s in range(1, 1 << n)]
    chosen = rng.sample(subsets, rng.randint(1, len(subsets)))
    weights = [rng.random() ** 2 for _ in chosen]  # squared: some masses near 0
    total = sum(weights)
    return MassFunction({tuple(x for i, x in enumerate(elements) if s >> i & 1): w / total
                         for s, w in zip(chosen, weights)}, frame=elements)


def test_against_brute_force_on_hundreds_of_random_mass_functions():
    rng = random.Random(20250401)
    checked = 0
    for _ in range(400):
        n = rng.randint(2, 4)
        elements = ELEMENTS[:n]
        m1, m2 = random_mass(rng, n), random_mass(rng, n)
        b1, b2 = to_bits(m1, elements), to_bits(m2, elements)
        for a in range(1 << n):
            subset = [x for i, x in enumerate(elements) if a >> i & 1]
            assert belief(m1, subset) == pytest.approx(bf_belief(b1, a), abs=1e-12)
            assert plausibility(m1, subset) == pytest.approx(bf_plausibility(b1, a), abs=1e-12)
        betp = pignistic(m1)
        assert [betp[x] for x in elements] == pytest.approx(bf_pignistic(b1, n), abs=1e-12)
        for rule in ("dempster", "yager"):
            expected, k_expected = bf_combine(b1, b2, n, rule)
            if rule == "dempster" and k_expected >= 1 - 1e-12:
                with pytest.raises(EvidenceError, match="total conflict"):
                    combine(m1, m2, rule=rule)
                continue
            m12, k = combine(m1, m2, rule=rule)
            assert k == pytest.approx(k_expected, abs=1e-12)
            got = to_bits(m12, elements)
            for s in set(got) | set(expected):
                assert got.get(s, 0.0) == pytest.approx(expected.get(s, 0.0), abs=1e-9)
            checked += 1
    assert checked > 700


# --- hypothesis properties --------------------------------------------------------------

@st.composite
def masses(draw, n=None):
    n = draw(st.integers(2, 4)) if n is None else n
    elements = ELEMENTS[:n]
    subsets = draw(st.lists(st.integers(1, (1 << n) - 1), min_size=1, max_size=6, unique=True))
    weights = draw(st.lists(st.floats(0.01, 1.0), min_size=len(subsets), max_size=len(subsets)))
    total = sum(weights)
    return MassFunction({tuple(x for i, x in enumerate(elements) if s >> i & 1): w / total
                         for s, w in zip(subsets, weights)}, frame=elements)


def all_subsets(frame):
    items = sorted(frame)
    return [c for r in range(len(items) + 1) for c in itertools.combinations(items, r)]


def total(m: MassFunction) -> float:
    return math.fsum(v for _, v in m.items())


@settings(max_examples=200, deadline=None, derandomize=True)
@given(masses())
def test_bel_below_pl_and_duality(m):
    for a in all_subsets(m.frame):
        bel, pl = m.belief(a), m.plausibility(a)
        assert 0.0 <= bel <= pl + 1e-12 <= 1.0 + 1e-12
        complement = tuple(m.frame - set(a))
        assert pl == pytest.approx(1.0 - m.belief(complement), abs=1e-12)
    assert sum(pignistic(m).values()) == pytest.approx(1.0)


@settings(max_examples=200, deadline=None, derandomize=True)
@given(st.integers(2, 4).flatmap(lambda n: st.tuples(masses(n), masses(n))))
def test_combination_sums_to_one_and_is_commutative(pair):
    m1, m2 = pair
    try:
        m12, k12 = combine(m1, m2)
    except EvidenceError:
        with pytest.raises(EvidenceError):
            combine(m2, m1)
        return
    m21, k21 = combine(m2, m1)
    assert total(m12) == pytest.approx(1.0, abs=1e-12)
    assert m12.isclose(m21, 1e-12) and k12 == pytest.approx(k21, abs=1e-15)


@settings(max_examples=200, deadline=None, derandomize=True)
@given(st.integers(2, 4).flatmap(lambda n: st.tuples(masses(n), masses(n), masses(n))))
def test_dempster_is_associative(triple):
    m1, m2, m3 = triple
    try:
        left = combine(combine(m1, m2)[0], m3)[0]
        right = combine(m1, combine(m2, m3)[0])[0]
    except EvidenceError:
        assume(False)
    assert left.isclose(right, 1e-9)


@settings(max_examples=200, deadline=None, derandomize=True)
@given(masses())
def test_vacuous_mass_is_neutral(m):
    for rule in ("dempster", "yager"):
        out, k = combine(m, MassFunction.vacuous(m.frame), rule=rule)
        assert k == 0.0 and out.isclose(m, 1e-12)


@settings(max_examples=200, deadline=None, derandomize=True)
@given(st.integers(2, 4).flatmap(lambda n: st.tuples(masses(n), masses(n))))
def test_yager_keeps_total_mass_with_the_conflict_on_theta(pair):
    m1, m2 = pair
    out, k = combine(m1, m2, rule="yager")
    assert total(out) == pytest.approx(1.0, abs=1e-12)
    theta = m1.frame | m2.frame
    on_theta = math.fsum(ma * mb for a, ma in m1.items() for b, mb in m2.items() if a & b == theta)
    assert out[theta] == pytest.approx(on_theta + k, abs=1e-12)
    if k < 1.0 - 1e-9:  # where Dempster is defined, Yager is it before renormalising
        dempster, _ = combine(m1, m2)
        for focal in dempster.focal() - {theta}:
            assert out[focal] == pytest.approx(dempster[focal] * (1 - k), abs=1e-9)


# --- the interval operators are Dempster's rule on the product frame ---------------------

A, NA, B, NB = "A", "¬A", "B", "¬B"
PRODUCT = tuple(itertools.product((A, NA), (B, NB)))


def lift(interval: Interval, variable: int) -> MassFunction:
    """The cylindrical extension of a binary interval onto {A,¬A}×{B,¬B}."""
    true, false = ((A, NA), (B, NB))[variable]
    m_t, m_f, m_theta = interval.masses
    return MassFunction({tuple(w for w in PRODUCT if w[variable] == true): m_t,
                         tuple(w for w in PRODUCT if w[variable] == false): m_f,
                         PRODUCT: m_theta}, frame=PRODUCT)


unit = st.floats(0.0, 1.0, allow_nan=False)
intervals = st.tuples(unit, unit).map(lambda ab: Interval(min(ab), max(ab)))


@settings(max_examples=300, deadline=None, derandomize=True)
@given(intervals, intervals)
def test_and_or_not_equal_dempster_on_the_product_frame(a, b):
    joint, k = combine(lift(a, 0), lift(b, 1))
    assert k == 0.0  # evidence on different variables never conflicts
    both = [(A, B)]
    either = [w for w in PRODUCT if w != (NA, NB)]
    conj, disj = a & b, a | b
    assert joint.belief(both) == pytest.approx(conj.bel, abs=1e-12)
    assert joint.plausibility(both) == pytest.approx(conj.pl, abs=1e-12)
    assert joint.belief(either) == pytest.approx(disj.bel, abs=1e-12)
    assert joint.plausibility(either) == pytest.approx(disj.pl, abs=1e-12)
    binary = MassFunction.binary(a, true=A, false=NA)
    assert tuple(binary.interval([NA])) == pytest.approx(tuple(~a), abs=1e-12)


def rule_mass(rule: Interval) -> MassFunction:
    """A → B as a material implication: m(¬A∨B) = αR, m(A∧¬B) = 1 − βR, m(Θ) = βR − αR."""
    return MassFunction({tuple(w for w in PRODUCT if w != (A, NB)): rule.bel,
                         ((A, NB),): 1.0 - rule.pl,
                         PRODUCT: rule.pl - rule.bel}, frame=PRODUCT)


def b_interval(m: MassFunction) -> tuple[float, float]:
    b_true = [w for w in PRODUCT if w[1] == B]
    return m.belief(b_true), m.plausibility(b_true)


@settings(max_examples=300, deadline=None, derandomize=True)
@given(intervals, intervals)
def test_modus_ponens_forms_are_combinations_on_the_product_frame(a, r):
    # material = conjunctive combination with the conflict sent to ignorance (Yager)
    yager, _ = combine(lift(a, 0), rule_mass(r), rule="yager")
    assert b_interval(yager) == pytest.approx(tuple(modus_ponens(a, r)), abs=1e-12)
    # renormalised = Dempster's rule proper
    try:
        dempster, _ = combine(lift(a, 0), rule_mass(r))
    except EvidenceError:
        with pytest.raises(EvidenceError):
            modus_ponens(a, r, form="renormalised")
    else:
        assert b_interval(dempster) == pytest.approx(
            tuple(modus_ponens(a, r, form="renormalised")), abs=1e-9)
    # conditional = the material form fed only with what is believed of A
    assert tuple(modus_ponens(a, r, form="conditional")) == pytest.approx(
        tuple(modus_ponens(Interval(a.bel, a.bel), r)), abs=1e-12)


# --- construction and validation --------------------------------------------------------

def test_access_and_frame():
    m = MassFunction({("a",): 0.5, frozenset({"a", "b"}): 0.5, ("c",): 0.0})
    assert m.frame == {"a", "b"}  # the union of the focal elements; zero masses dropped
    assert m[("a",)] == 0.5 and m[["b", "a"]] == 0.5 and m[("b",)] == 0.0
    assert m.focal() == {frozenset({"a"}), frozenset({"a", "b"})}
    framed = MassFunction({("a",): 1.0}, frame=("a", "b", "c"))
    assert framed.frame == {"a", "b", "c"} and framed.plausibility(("b",)) == 0.0
    assert MassFunction.binary(Interval(0.2, 0.7)).interval(["x"]) == Interval(0.2, 0.7)


@pytest.mark.parametrize("mapping, frame, message", [
    ({("a",): -0.1, ("b",): 1.1}, None, "in \\[0, 1\\]"),
    ({("a",): 0.5, ("b",): 0.4}, None, "sum to 1"),
    ({("a",): float("nan"), ("b",): 1.0}, None, "in \\[0, 1\\]"),
    ({(): 0.2, ("b",): 0.8}, None, "empty set"),
    ({("a",): 0.5, ("z",): 0.5}, ("a", "b"), "not in the frame"),
    ({"knife": 1.0}, None, "string"),
    ({("a",): "lots"}, None, "number"),
])
def test_invalid_mass_functions_are_refused_with_a_clear_line(mapping, frame, message):
    with pytest.raises(EvidenceError, match=message) as info:
        MassFunction(mapping, frame)
    assert isinstance(info.value, IntentError) and "\n" not in str(info.value)


def test_total_conflict_is_an_error_for_dempster_and_ignorance_for_yager():
    m1 = MassFunction({("a",): 1.0}, ("a", "b"))
    m2 = MassFunction({("b",): 1.0}, ("a", "b"))
    with pytest.raises(EvidenceError, match="total conflict"):
        combine(m1, m2)
    out, k = combine(m1, m2, rule="yager")
    assert k == 1.0 and out[("a", "b")] == 1.0
    with pytest.raises(EvidenceError, match="unknown combination rule"):
        combine(m1, m2, rule="murphy")


def test_questions_outside_the_frame_are_refused():
    m = MassFunction({("a",): 1.0}, ("a", "b"))
    with pytest.raises(EvidenceError, match="not in the frame"):
        m.belief(("c",))


# --- dependencies -----------------------------------------------------------------------

def test_the_ds_layer_imports_no_heavy_package():
    code = ("import sys, intent.ds; "
            "bad = [m for m in ('problog', 'pysdd', 'torch', 'mujoco', 'dm_control', 'cv2', "
            "'numpy') if m in sys.modules]; print(','.join(bad))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True)
    assert out.stdout.strip() == ""


def test_frames_of_different_size_combine_on_their_union():
    m1 = MassFunction({("a",): 0.7, ("a", "b"): 0.3}, ("a", "b"))
    m2 = MassFunction({("b",): 0.6, ("c",): 0.4}, ("b", "c"))
    out, k = combine(m1, m2, rule="yager")
    assert out.frame == {"a", "b", "c"}
    assert k == pytest.approx(0.7 + 0.3 * 0.4)
    assert out[("a", "b", "c")] == pytest.approx(k) and out[("b",)] == pytest.approx(0.18)
    dempster, k2 = combine(m1, m2)
    assert k2 == pytest.approx(k) and dempster[("b",)] == pytest.approx(1.0)


@settings(max_examples=300, deadline=None, derandomize=True)
@given(intervals, intervals)
def test_fuse_is_combine_on_the_binary_frame(a, b):
    from intent.ds import fuse
    ma, mb = MassFunction.binary(a), MassFunction.binary(b)
    for rule in ("dempster", "yager"):
        try:
            joint, k = combine(ma, mb, rule=rule)
        except EvidenceError:
            with pytest.raises(EvidenceError, match="total conflict"):
                fuse(a, b, rule=rule)
            continue
        fused, k2 = fuse(a, b, rule=rule)
        assert k2 == pytest.approx(k, abs=1e-12)
        assert tuple(fused) == pytest.approx(tuple(joint.interval(["x"])), abs=1e-9)


def test_fuse_known_values():
    from intent.ds import fuse
    # two detectors: [0.8, 0.9] and [0.6, 1.0]; K = 0.8·0 + 0.1·0.6 = 0.06
    out, k = fuse(Interval(0.8, 0.9), Interval(0.6, 1.0))
    assert k == pytest.approx(0.06)
    assert out.bel == pytest.approx((0.48 + 0.8 * 0.4 + 0.1 * 0.6) / 0.94)
    assert out.pl == pytest.approx(1 - (0.1 * 0.4) / 0.94)
    with pytest.raises(EvidenceError, match="total conflict"):
        fuse(Interval(1, 1), Interval(0, 0))
    assert fuse(Interval(1, 1), Interval(0, 0), rule="yager") == (Interval(0.0, 1.0), 1.0)
