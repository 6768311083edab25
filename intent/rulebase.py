"""Find, load and lint a rule base directory (``logic/*.pl``).

A rule base is a directory of ProbLog files (SPEC §2–§4). This module reads them once,
answers "what is in it" (objects, classes, parts, tasks, actions, default parts, fusion
rules) from the declaration facts, and checks it (:meth:`RuleBase.lint`). It knows the
*vocabulary* the files use, never the domain: every name comes from the files.

Declarations the rule base must make (see ``logic/README.md``)::

    class(C).                 object_class(Object, Class).    subclass_of(Sub, Super).
    part_name(P).             default_part(Object, Part).
    task_name(T).             action_name(A).
    P::task(X, T, O ...) :- ...        P::action(X, A, O, Part) :- ...
    fusion(Id, Task, Objects, Parts, Actions, Steps, [Bel, Pl], E1) :- ...

The stock rule base is found as the data package ``intent.logic`` of an installed
distribution first, then as ``logic/`` of the checkout this file lives in.
"""
from __future__ import annotations

import importlib.resources
from dataclasses import dataclass, field
from pathlib import Path

from intent.errors import RuleBaseError

#: The predicates the scene contributes (intent.engine writes them); the rule files use
#: them without defining them.
SCENE_PREDICATES = (("object", 1), ("has_part", 2))


@dataclass(frozen=True)
class LintProblem:
    """One problem of a rule base: ``str()`` is ``file:line: message``."""

    file: str
    line: int
    message: str

    def __str__(self) -> str:
        return f"{self.file}:{self.line}: {self.message}"


@dataclass
class RuleClause:
    """One clause of a rule file with where it came from (for messages and export)."""

    file: str            # file name inside the rule base directory
    line: int            # 1-based line of the clause (of its ``:-`` for rules)
    term: object         # the problog Term / Clause / Or as parsed
    text: str | None = None   # the clause's own source text (None if it could not be cut)
    span: tuple | None = None  # (start, end) character offsets of ``text`` in its file


@dataclass
class RuleFile:
    """A rule file's text, its clauses and its syntax error (if any)."""

    name: str
    path: Path
    text: str
    clauses: list = field(default_factory=list)
    syntax_error: LintProblem | None = None


def stock_directory() -> Path:
    """The stock rule base: the installed ``intent.logic`` package, else ``./logic``."""
    try:
        installed = importlib.resources.files("intent.logic")
        # A namespace package (logic/ has no __init__.py) gives a MultiplexedPath, whose
        # str() is not a path: take the directory of its first rule file.
        for entry in installed.iterdir():
            if entry.name.endswith(".pl"):
                return Path(str(entry)).parent
    except (ModuleNotFoundError, TypeError, ValueError, OSError):
        pass
    checkout = Path(__file__).resolve().parents[1] / "logic"
    if checkout.is_dir():
        return checkout
    raise RuleBaseError("no rule base found: neither the installed package intent.logic "
                        f"nor {checkout} exists; pass --logic DIR")


def _line_of(text: str, offset: int) -> int:
    return text.count("\n", 0, max(0, offset)) + 1


def clause_spans(text: str) -> list[tuple[int, int]]:
    """Character spans ``(start, end)`` of the clauses of a Prolog text, end after the '.'.

    A clause ends at a '.' followed by white space, '%' or the end of the text, outside
    quotes and comments ('0.9' does not end a clause). Used to cut each clause's own text
    (export rewrites some clauses and keeps the rest verbatim).
    """
    spans = []
    i, n = 0, len(text)
    start = None
    while i < n:
        c = text[i]
        if c == "%":
            j = text.find("\n", i)
            i = n if j < 0 else j + 1
            continue
        if c == "/" and text.startswith("/*", i):
            j = text.find("*/", i + 2)
            i = n if j < 0 else j + 2
            continue
        if start is None:
            if c.isspace():
                i += 1
                continue
            start = i
        if c in "'\"":
            j = i + 1
            while j < n:
                if text[j] == c:
                    if j + 1 < n and text[j + 1] == c:   # '' escapes a quote
                        j += 2
                        continue
                    break
                j += 1
            i = j + 1
            continue
        if c == "." and (i + 1 == n or text[i + 1].isspace() or text[i + 1] == "%"):
            spans.append((start, i + 1))
            start = None
        i += 1
    return spans


def _parse_file(name: str, path: Path) -> RuleFile:
    from problog.errors import ParseError
    from problog.program import PrologString

    text = path.read_text(encoding="utf-8")
    rf = RuleFile(name=name, path=path, text=text)
    try:
        terms = list(PrologString(text))
    except ParseError as exc:
        line = getattr(exc, "location", (None, None, None))
        line = line[1] if isinstance(line, tuple) and len(line) > 1 and line[1] else 1
        message = str(exc).split(" at ")[0] if " at " in str(exc) else str(exc)
        rf.syntax_error = LintProblem(name, int(line), f"syntax error: {message}")
        return rf
    spans = clause_spans(text)
    cut = len(spans) == len(terms)
    for k, term in enumerate(terms):
        location = getattr(term, "location", None)
        offset = location[1] if isinstance(location, tuple) else None
        if cut:
            start, end = spans[k]
            line = _line_of(text, start)
            src = text[start:end]
        else:
            line = _line_of(text, offset) if isinstance(offset, int) else 1
            src = None
        rf.clauses.append(RuleClause(name, line, term, src, spans[k] if cut else None))
    return rf


def _name(term) -> str | None:
    """A constant's name, or None for a variable / compound / number."""
    from problog.logic import Term, Var, Constant
    if isinstance(term, Var) or isinstance(term, Constant):
        return None
    if isinstance(term, Term) and term.arity == 0:
        return term.functor if isinstance(term.functor, str) else None
    return None


def head_and_body(term):
    """``(head, body)`` of a clause or fact (body None for a fact); an annotated
    disjunction's head is the list of its heads."""
    from problog.logic import AnnotatedDisjunction, Clause, Or
    if isinstance(term, AnnotatedDisjunction):
        return list(term.heads), term.body
    if isinstance(term, Clause):
        return term.head, term.body
    if isinstance(term, Or):
        return list(term.to_list()), None
    return term, None


class RuleBase:
    """A loaded rule base directory. Use :meth:`load`."""

    def __init__(self, directory: Path, files: list[RuleFile]):
        self.directory = Path(directory)
        self.files = files
        self._read_declarations()

    # -- loading --------------------------------------------------------------------------

    @classmethod
    def load(cls, logic_dir=None) -> "RuleBase":
        """Read every ``*.pl`` of ``logic_dir`` (None: the stock rule base), in name order.

        Raises :class:`RuleBaseError` when the directory is missing or holds no rule file.
        A file with a syntax error is kept (its clauses empty) so that :meth:`lint` can
        report it; :meth:`check_loadable` raises for it.
        """
        directory = stock_directory() if logic_dir is None else Path(logic_dir)
        if not directory.is_dir():
            raise RuleBaseError(f"{directory}: rule base directory not found")
        paths = sorted(directory.glob("*.pl"))
        if not paths:
            raise RuleBaseError(f"{directory}: no *.pl rule files in the rule base directory")
        return cls(directory, [_parse_file(p.name, p) for p in paths])

    def check_loadable(self) -> None:
        """Raise :class:`RuleBaseError` (file:line) for the first file that did not parse."""
        for rf in self.files:
            if rf.syntax_error is not None:
                raise RuleBaseError(str(rf.syntax_error))

    def clauses(self):
        """Every clause of every file, in file order."""
        for rf in self.files:
            yield from rf.clauses

    # -- declarations ---------------------------------------------------------------------

    def _facts(self, functor: str, arity: int):
        for rc in self.clauses():
            head, body = head_and_body(rc.term)
            if body is None and not isinstance(head, list) \
                    and getattr(head, "functor", None) == functor \
                    and head.arity == arity and head.probability is None:
                yield rc, head.args

    def _read_declarations(self) -> None:
        def names(functor, arity=1, index=0):
            out = []
            for _, args in self._facts(functor, arity):
                n = _name(args[index])
                if n is not None and n not in out:
                    out.append(n)
            return tuple(out)

        self.classes = names("class")
        self.parts = names("part_name")
        self.tasks = names("task_name")
        self.actions = names("action_name")
        self.objects = names("object_class", 2, 0)
        self.subclasses = tuple((_name(a[0]), _name(a[1]))
                                for _, a in self._facts("subclass_of", 2))
        self.object_classes = tuple((_name(a[0]), _name(a[1]))
                                    for _, a in self._facts("object_class", 2))
        direct: dict[str, list[str]] = {}
        for o, c in self.object_classes:
            if c not in direct.setdefault(o, []):
                direct[o].append(c)
        self._direct_classes = direct
        defaults: dict[str, list[str]] = {}
        for _, args in self._facts("default_part", 2):
            obj, part = _name(args[0]), _name(args[1])
            if obj is not None and part is not None and part not in defaults.setdefault(obj, []):
                defaults[obj].append(part)
        self._defaults = {k: tuple(v) for k, v in defaults.items()}
        # The group sizes the OT rules cover: task(X, T, O1..On) has arity n + 2.
        sizes = set()
        for rc in self.clauses():
            for head in _heads(rc.term):
                if head.functor == "task" and head.arity >= 3:
                    sizes.add(head.arity - 2)
        self.group_sizes = tuple(sorted(sizes))

    def default_parts(self, obj: str) -> tuple[str, ...]:
        """The parts ``obj`` has when a scene does not list them (rule file order)."""
        return self._defaults.get(obj, ())

    def classes_of(self, obj: str) -> tuple[str, ...]:
        """The classes ``obj`` belongs to, directly and through ``subclass_of``."""
        direct = list(self._direct_classes.get(obj, ()))
        out = list(direct)
        frontier = list(direct)
        while frontier:
            c = frontier.pop()
            for sub, sup in self.subclasses:
                if sub == c and sup not in out:
                    out.append(sup)
                    frontier.append(sup)
        return tuple(out)

    def problog_program(self):
        """All clauses as one problog ``SimpleProgram`` (raises if a file did not parse)."""
        from problog.program import SimpleProgram
        self.check_loadable()
        program = SimpleProgram()
        for rc in self.clauses():
            program.add_clause(rc.term)
        return program

    # -- lint -----------------------------------------------------------------------------

    def lint(self) -> list[LintProblem]:
        """Every problem of the rule base, as ``file:line: message`` (empty: clean)."""
        return _Linter(self).run()

    def __repr__(self) -> str:
        return (f"RuleBase({str(self.directory)!r}: {len(self.objects)} objects, "
                f"{len(self.tasks)} tasks, {len(self.parts)} parts, {len(self.actions)} actions)")


def _heads(term):
    """The head atoms of a clause, fact or annotated disjunction."""
    head, _ = head_and_body(term)
    return head if isinstance(head, list) else [head]



# ==== lint ===============================================================================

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

_CONTROL = {(",", 2), (";", 2), ("->", 2), ("\\+", 1), ("not", 1), ("call", 1)}


def _list_items(term):
    """Python list of a Prolog list term (None if it is not a proper list)."""
    from problog.logic import Term
    items = []
    while isinstance(term, Term) and term.functor == "." and term.arity == 2:
        items.append(term.args[0])
        term = term.args[1]
    if isinstance(term, Term) and term.functor == "[]" and term.arity == 0:
        return items
    return None


def _subterms(term):
    from problog.logic import Term
    stack = [term]
    while stack:
        t = stack.pop()
        if isinstance(t, list):
            stack.extend(t)
            continue
        if isinstance(t, Term):
            yield t
            stack.extend(a for a in t.args)


def _body_literals(body):
    """The called literals of a clause body (through , ; -> \\+ not call)."""
    from problog.logic import And, Not, Or, Term
    stack = [body]
    while stack:
        t = stack.pop()
        if t is None:
            continue
        if isinstance(t, (And, Or)):
            stack.extend([t.op1, t.op2])
        elif isinstance(t, Not):
            stack.append(t.child)
        elif isinstance(t, Term) and (t.functor, t.arity) in _CONTROL:
            stack.extend(t.args)
        elif isinstance(t, Term):
            yield t


class _Linter:
    """The checks of ``intent lint`` (SPEC §8), one method per kind of problem."""

    def __init__(self, rb: RuleBase):
        self.rb = rb
        self.problems: list[LintProblem] = []

    def add(self, rc_or_file, line_or_msg, message=None) -> None:
        if message is None:
            rc = rc_or_file
            self.problems.append(LintProblem(rc.file, rc.line, line_or_msg))
        else:
            self.problems.append(LintProblem(rc_or_file, line_or_msg, message))

    def run(self) -> list[LintProblem]:
        for rf in self.rb.files:
            if rf.syntax_error is not None:
                self.problems.append(rf.syntax_error)
        self.check_declarations()
        self.check_probabilities()
        vocabulary_ok = self.check_vocabulary()
        predicates_ok = self.check_predicates()
        self.check_task_rules()
        self.check_fusion_rules()
        syntax_ok = all(rf.syntax_error is None for rf in self.rb.files)
        if syntax_ok and predicates_ok and vocabulary_ok:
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
        for rc, args in rb._facts("object_class", 2):
            obj = _name(args[0])
            if obj is not None and obj not in seen:
                seen.add(obj)
                if not rb.default_parts(obj):
                    self.add(rc, f"object {obj} has no default_part({obj}, Part) fact")

    def check_probabilities(self) -> None:
        from problog.logic import Constant
        for rc in self.rb.clauses():
            total = 0.0
            heads = _heads(rc.term)
            for head in heads:
                p = getattr(head, "probability", None)
                if p is None:
                    continue
                if isinstance(p, Constant) or (hasattr(p, "is_constant") and p.is_constant()
                                               and isinstance(getattr(p, "value", None),
                                                              (int, float))):
                    value = float(p.value)
                    if not 0.0 <= value <= 1.0:
                        self.add(rc, f"probability {value:g} of {head.with_probability(None)} "
                                     "is outside [0, 1]")
                    total += value
            if len(heads) > 1 and total > 1.0 + 1e-9:
                self.add(rc, f"annotated disjunction sums to {total:g} > 1")

    def check_vocabulary(self) -> bool:
        rb = self.rb
        known = {"class": set(rb.classes), "part": set(rb.parts), "task": set(rb.tasks),
                 "action": set(rb.actions), "object": set(rb.objects)}
        ok = True
        for rc in rb.clauses():
            head, body = head_and_body(rc.term)
            for t in _subterms([head, body]):
                where = VOCABULARY.get((t.functor, t.arity))
                if where is None and t.functor == "task" and t.arity >= 3:
                    where = {1: "task"}
                if where is None:
                    continue
                for index, kind in where.items():
                    arg = t.args[index]
                    if kind == "part*":
                        values, kind = (_list_items(arg) or []), "part"
                    elif kind == "part?":
                        values, kind = [arg], "part"
                        if _name(arg) == "none":
                            continue
                    else:
                        values = [arg]
                    for v in values:
                        n = _name(v)
                        if n is not None and n not in known[kind]:
                            ok = False
                            self.add(rc, f"unknown {kind} {n!r} in {t.functor}/{t.arity} "
                                         f"(declared: {', '.join(sorted(known[kind])) or 'none'})")
        return ok

    def check_predicates(self) -> bool:
        from problog.engine import DefaultEngine
        defined = {f"{f}/{a}" for f, a in SCENE_PREDICATES}
        for rc in self.rb.clauses():
            for h in _heads(rc.term):
                if hasattr(h, "functor"):
                    defined.add(f"{h.functor}/{h.arity}")
        defined |= set(DefaultEngine().get_builtins())
        ok = True
        for rc in self.rb.clauses():
            _, body = head_and_body(rc.term)
            for lit in _body_literals(body):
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
            rid = _name(head.args[0])
            if rid is None:
                self.add(rc, "fusion rule id must be a constant such as r1")
            elif rid in first:
                other = first[rid]
                self.add(rc, f"duplicate rule id {rid} (first at {other.file}:{other.line})")
            else:
                first[rid] = rc
            interval = _list_items(head.args[6])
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
                if _list_items(head.args[index]) is None:
                    self.add(rc, f"rule {rid}: {what} must be a list")
            objects = _list_items(head.args[2]) or []
            if len(objects) not in self.rb.group_sizes:
                self.add(rc, f"rule {rid}: {len(objects)} objects, but task rules cover "
                             f"groups of {', '.join(map(str, self.rb.group_sizes)) or 'no'} "
                             "objects")
            self.check_fusion_consistency(rc, rid, head)

    def check_fusion_consistency(self, rc, rid, head) -> None:
        """Steps act on the rule's parts and objects; one E1 target per object."""
        objects = {str(o) for o in _list_items(head.args[2]) or []}
        parts = {(str(p.args[0]), str(p.args[1])) for p in _list_items(head.args[3]) or []
                 if getattr(p, "functor", None) == "part" and p.arity == 2}
        for step in _list_items(head.args[5]) or []:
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
            elif _name(target) not in ("none", "default"):
                self.add(rc, f"rule {rid}: step target {target} must be none, default or "
                             "on(Object, Part)")
        e1 = _list_items(head.args[7]) or []
        if len(e1) != len(objects):
            self.add(rc, f"rule {rid}: {len(e1)} E1 targets for {len(objects)} objects "
                         "(one e1(Action, Object, Part) per object)")

    def check_coverage(self) -> None:
        """Every derivable (objects, task) pair has exactly one fusion instance.

        Derivability is computed with every object of the rule base attended at once with
        its default parts: task rules look at their own objects only, so each single
        object and each ordered pair of distinct objects is covered in one query. Above
        :data:`COVERAGE_ALL_OBJECTS` objects (pairs grow quadratically) one object per
        (classes, default parts) signature stands for the others: exact for rules written
        on classes and parts, as the schema asks.
        """
        from problog.engine import DefaultEngine
        from problog.logic import Clause, Term

        rb = self.rb
        attended = list(rb.objects)
        if len(attended) > COVERAGE_ALL_OBJECTS:
            seen, attended = set(), []
            for obj in rb.objects:
                signature = (frozenset(rb.classes_of(obj)), frozenset(rb.default_parts(obj)))
                if signature not in seen:
                    seen.add(signature)
                    attended.append(obj)
        engine = DefaultEngine()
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
                            _name(o) is not None for o in ans[1:]):
                        continue
                    derivable.setdefault((group, str(ans[1])), []).append(rc)
            instances: dict[tuple, list[str]] = {}
            for ans in engine.query(db, Term("fusion", *([None] * 8))):
                objects = _list_items(ans[2]) or []
                key = (tuple(str(o) for o in objects), str(ans[1]))
                instances.setdefault(key, []).append(str(ans[0]))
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
            elif len(rules) > 1:
                self.add(rc, f"{label} has {len(rules)} fusion rules ({', '.join(rules)}); "
                             "it needs exactly one")


__all__ = ["RuleBase", "LintProblem", "RuleClause", "RuleFile", "stock_directory",
           "clause_spans", "SCENE_PREDICATES"]
