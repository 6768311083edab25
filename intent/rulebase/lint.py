"""The checks of ``intent lint`` (SPEC §8): every problem of a rule base as file:line."""
from __future__ import annotations

from intent.rulebase.clauses import RuleClause
from intent.rulebase.problem import LintProblem
from intent.rulebase.terms import (body_literals, head_and_body, heads, list_items, name_of,
                                   subterms)

#: The predicates the scene contributes (intent.engine writes them); the rule files use
#: them without defining them.
SCENE_PREDICATES = (("object", 1), ("has_part", 2))

#: Where the rule base's vocabulary appears: (functor, arity) -> {argument index: kind}.
#: "part*" is a list of parts; "part?" a part or ``none``. These are the predicates of the
#: rule base's schema (logic/README.md), not domain names.
VOCABULARY = {
    ("isa", 2): {1: "class"},
    ("object_class", 2): {1: "class"},
    ("subclass_of", 2): {0: "class", 1: "class"},
    ("has_part", 2): {1: "part"},
    ("default_part", 2): {0: "object", 1: "part"},
    ("action", 4): {1: "action", 3: "part"},
    ("tool_action", 2): {0: "part", 1: "action"},
    ("task_kind", 2): {0: "task"},
    ("first_part", 3): {1: "part*"},
    ("fusion", 8): {1: "task"},
    ("part", 2): {1: "part"},
    ("act", 3): {1: "part", 2: "action"},
    ("step", 4): {0: "action", 2: "part?"},
    ("on", 2): {1: "part"},
    ("e1", 3): {0: "action", 2: "part"},
}
#: Up to this many objects lint checks every object and ordered pair; above, one object per
#: (classes, default parts) signature.
COVERAGE_ALL_OBJECTS = 40


def _short(message, limit: int = 300) -> str:
    message = str(message)
    return message if len(message) <= limit else message[:limit - 1] + "…"


class Linter:
    """The checks of ``intent lint`` (SPEC §8), one method per kind of problem.

    ``alternatives`` accepts more than one fusion rule for a derivable (objects, task)
    pair: ways of doing a task that the reasoner proposes side by side and learns between
    from the user's answers. The stock rule base has exactly one (SPEC §4).
    """

    def __init__(self, rb, alternatives: bool = False):
        self.rb = rb
        self.alternatives = alternatives
        self.problems: list[LintProblem] = []

    def add(self, rc_or_file, line_or_msg, message=None) -> None:
        if message is None:
            rc = rc_or_file
            self.problems.append(LintProblem(rc.file, rc.line, _short(line_or_msg)))
        else:
            self.problems.append(LintProblem(rc_or_file, line_or_msg, _short(message)))

    def run(self) -> list[LintProblem]:
        for rf in self.rb.files:
            if rf.syntax_error is not None:
                self.problems.append(rf.syntax_error)
        self.check_declarations()
        load_ok = self.check_load()
        vocabulary_ok = self.check_vocabulary()
        predicates_ok = self.check_predicates()
        self.check_task_rules()
        self.check_fusion_rules()
        # Nothing runs unless the rule base is pure logic with valid probabilities.
        if load_ok and predicates_ok and vocabulary_ok:
            self.check_coverage()
        return self.problems

    # -- declarations ---------------------------------------------------------------------

    def check_declarations(self) -> None:
        rb = self.rb
        for kind, names in (("class", rb.classes), ("part_name", rb.parts),
                            ("task_name", rb.tasks), ("action_name", rb.actions),
                            ("object_class", rb.objects)):
            if not names and all(rf.syntax_error is None for rf in rb.files):
                self.add(rb.files[0].name, 1, f"no {kind}/.. declarations in the rule base")
        seen = set()
        for rc, args in rb.facts("object_class", 2):
            obj = name_of(args[0])
            if obj is not None and obj not in seen:
                seen.add(obj)
                if not rb.default_parts(obj):
                    self.add(rc, f"object {obj} has no default_part({obj}, Part) fact")

    def check_load(self) -> bool:
        """Constructs outside pure logic and probability labels problog would refuse (the
        rule base's :meth:`~intent.rulebase.RuleBase.load_problems`)."""
        if any(rf.syntax_error is not None for rf in self.rb.files):
            return False
        problems = self.rb.load_problems()
        self.problems.extend(problems)
        return not problems

    def check_vocabulary(self) -> bool:
        rb = self.rb
        known = {"class": set(rb.classes), "part": set(rb.parts), "task": set(rb.tasks),
                 "action": set(rb.actions), "object": set(rb.objects)}
        ok = True
        for rc in rb.clauses():
            head, body = head_and_body(rc.term)
            for t in subterms([head, body]):
                where = VOCABULARY.get((t.functor, t.arity))
                if where is None and t.functor == "task" and t.arity >= 3:
                    where = {1: "task"}
                if where is None:
                    continue
                for index, kind in where.items():
                    arg = t.args[index]
                    if kind == "part*":
                        values, kind = (list_items(arg) or []), "part"
                    elif kind == "part?":
                        values, kind = [arg], "part"
                        if name_of(arg) == "none":
                            continue
                    else:
                        values = [arg]
                    for v in values:
                        n = name_of(v)
                        if n is not None and n not in known[kind]:
                            ok = False
                            self.add(rc, f"unknown {kind} {n!r} in {t.functor}/{t.arity} "
                                         f"(declared: {', '.join(sorted(known[kind])) or 'none'})")
        return ok

    def check_predicates(self) -> bool:
        from problog.logic import Var

        from intent.engine.limits import problog_builtins
        from intent.rulebase.safety import libraries_used, library_exports
        defined = {f"{f}/{a}" for f, a in SCENE_PREDICATES}
        for rc in self.rb.clauses():
            for h in heads(rc.term):
                if hasattr(h, "functor"):
                    defined.add(f"{h.functor}/{h.arity}")
        defined |= set(problog_builtins()) | {"forall/2"}
        for library in libraries_used(self.rb):
            defined |= library_exports(library)
        ok = True
        for rc in self.rb.clauses():
            _, body = head_and_body(rc.term)
            for lit in body_literals(body):
                if isinstance(lit, Var):
                    continue    # a variable goal: refused by the safety check
                functor = str(lit.functor)
                if len(functor) > 1 and functor[0] == functor[-1] == "'":
                    functor = functor[1:-1]    # problog keeps operators quoted: '\\='
                sig = f"{functor}/{lit.arity}"
                if sig not in defined:
                    ok = False
                    hint = ""
                    if lit.arity == 1 and lit.functor in self.rb.classes:
                        hint = f" (classes are tested as isa(O, {lit.functor}))"
                    elif lit.arity == 1:
                        hint = " (an unknown class?)"
                    self.add(rc, f"unknown predicate {sig}: no clause defines it{hint}")
        return ok

    # -- task and fusion rules ------------------------------------------------------------

    def task_clauses(self):
        for rc in self.rb.clauses():
            head, _ = head_and_body(rc.term)
            if not isinstance(head, list) and getattr(head, "functor", None) == "task" \
                    and head.arity >= 3:
                yield rc

    def check_task_rules(self) -> None:
        for rc in self.task_clauses():
            head, _ = head_and_body(rc.term)
            if head.probability is None:
                self.add(rc, f"task rule {head} has no probability: it needs the class "
                             "prior that a learned habit replaces")

    def fusion_clauses(self):
        for rc in self.rb.clauses():
            head, _ = head_and_body(rc.term)
            if not isinstance(head, list) and getattr(head, "functor", None) == "fusion":
                yield rc

    def check_fusion_rules(self) -> None:
        first: dict[str, RuleClause] = {}
        for rc in self.fusion_clauses():
            head, _ = head_and_body(rc.term)
            if head.arity != 8:
                self.add(rc, f"fusion/{head.arity}: a fusion rule has 8 arguments "
                             "(Id, Task, Objects, Parts, Actions, Steps, [Bel, Pl], E1)")
                continue
            rid = name_of(head.args[0])
            if rid is None:
                self.add(rc, "fusion rule id must be a constant such as r1")
            elif rid in first:
                other = first[rid]
                self.add(rc, f"duplicate rule id {rid} (first at {other.file}:{other.line})")
            else:
                first[rid] = rc
            interval = list_items(head.args[6])
            values = []
            for v in interval or []:
                try:
                    values.append(float(v))
                except (TypeError, ValueError):
                    values = None
                    break
            if not values or len(values) != 2 or not 0.0 <= values[0] <= values[1] <= 1.0:
                self.add(rc, f"rule {rid}: interval {head.args[6]} must be [Bel, Pl] with "
                             "0 <= Bel <= Pl <= 1")
            for index, what in ((2, "objects"), (3, "parts"), (4, "actions"), (5, "steps"),
                                (7, "E1 targets")):
                if list_items(head.args[index]) is None:
                    self.add(rc, f"rule {rid}: {what} must be a list")
            objects = list_items(head.args[2]) or []
            if len(objects) not in self.rb.group_sizes:
                self.add(rc, f"rule {rid}: {len(objects)} objects, but task rules cover "
                             f"groups of {', '.join(map(str, self.rb.group_sizes)) or 'no'} "
                             "objects")
            self.check_fusion_consistency(rc, rid, head)

    def check_fusion_consistency(self, rc, rid, head) -> None:
        """Steps act on the rule's parts and objects; one E1 target per object."""
        objects = {str(o) for o in list_items(head.args[2]) or []}
        parts = {(str(p.args[0]), str(p.args[1])) for p in list_items(head.args[3]) or []
                 if getattr(p, "functor", None) == "part" and p.arity == 2}
        for step in list_items(head.args[5]) or []:
            if getattr(step, "functor", None) != "step" or step.arity != 4:
                self.add(rc, f"rule {rid}: {step} is not step(Action, Object, Part, Target)")
                continue
            obj, part, target = str(step.args[1]), str(step.args[2]), step.args[3]
            if obj not in objects:
                self.add(rc, f"rule {rid}: step {step} acts on {obj}, not one of the rule's "
                             "objects")
            if part != "none" and (obj, part) not in parts:
                self.add(rc, f"rule {rid}: step {step} uses part({obj}, {part}), which is "
                             "not among the rule's parts")
            if getattr(target, "functor", None) == "on" and target.arity == 2:
                where = (str(target.args[0]), str(target.args[1]))
                if where not in parts:
                    self.add(rc, f"rule {rid}: step {step} targets part({where[0]}, "
                                 f"{where[1]}), which is not among the rule's parts")
            elif name_of(target) not in ("none", "default"):
                self.add(rc, f"rule {rid}: step target {target} must be none, default or "
                             "on(Object, Part)")
        e1 = list_items(head.args[7]) or []
        if len(e1) != len(objects):
            self.add(rc, f"rule {rid}: {len(e1)} E1 targets for {len(objects)} objects "
                         "(one e1(Action, Object, Part) per object)")

    def check_coverage(self) -> None:
        """Every derivable (objects, task) pair has exactly one fusion instance (at least
        one with :attr:`alternatives`).

        Derivability is computed with every object of the rule base attended at once with
        its default parts: task rules look at their own objects only, so each single
        object and each ordered pair of distinct objects is covered in one query. Above
        :data:`COVERAGE_ALL_OBJECTS` objects (pairs grow quadratically) one object per
        (classes, default parts) signature stands for the others: exact for rules written
        on classes and parts, as the schema asks.
        """
        from problog.logic import Clause, Term

        from intent.engine.limits import safe_engine
        from intent.errors import RuleBaseError

        rb = self.rb
        attended = list(rb.objects)
        if len(attended) > COVERAGE_ALL_OBJECTS:
            seen, attended = set(), []
            for obj in rb.objects:
                signature = (frozenset(rb.classes_of(obj)), frozenset(rb.default_parts(obj)))
                if signature not in seen:
                    seen.add(signature)
                    attended.append(obj)
        engine = safe_engine(locate=rb.locate)
        try:
            db = engine.prepare(rb.problog_program()).extend()
            for obj in attended:
                db.add_fact(Term("object", Term(obj)))
                for part in rb.default_parts(obj):
                    db.add_fact(Term("has_part", Term(obj), Term(part)))
            derivable: dict[tuple, list[RuleClause]] = {}
            for k, rc in enumerate(self.task_clauses()):
                head, body = head_and_body(rc.term)
                probe = Term(f"intent_lint_probe_{k}", *head.args)
                db.add_clause(Clause(probe, body) if body is not None else probe)
                for ans in engine.query(db, Term(probe.functor, *([None] * head.arity))):
                    group = tuple(str(o) for o in ans[2:])
                    if len(set(group)) < len(group) or not all(
                            name_of(o) is not None for o in ans[1:]):
                        continue
                    derivable.setdefault((group, str(ans[1])), []).append(rc)
            instances: dict[tuple, list[str]] = {}
            for ans in engine.query(db, Term("fusion", *([None] * 8))):
                objects = list_items(ans[2]) or []
                key = (tuple(str(o) for o in objects), str(ans[1]))
                instances.setdefault(key, []).append(str(ans[0]))
        except RuleBaseError as exc:   # a limit or a refused built-in, with its clause
            file, line = getattr(exc, "file", None), getattr(exc, "line", None)
            reason = getattr(exc, "reason", str(exc))
            if file is None:
                file, line = rb.files[0].name, 1
            self.add(file, line, f"the rule base does not answer queries: {reason}")
            return
        except Exception as exc:  # problog's errors: report, do not crash the linter
            self.add(rb.files[0].name, 1, f"the rule base does not answer queries: {exc}")
            return
        for (group, task), clauses in sorted(derivable.items()):
            rules = instances.get((group, task), [])
            rc = clauses[0]
            label = f"task({task}, {'+'.join(group)})"
            if not rules:
                self.add(rc, f"{label} is derivable but no fusion rule gives it an action "
                             "sequence")
            elif len(rules) > 1 and not self.alternatives:
                self.add(rc, f"{label} has {len(rules)} fusion rules ({', '.join(rules)}); "
                             "it needs exactly one (--alternatives accepts ways of doing a "
                             "task side by side)")



__all__ = ["Linter", "VOCABULARY", "COVERAGE_ALL_OBJECTS", "SCENE_PREDICATES"]
