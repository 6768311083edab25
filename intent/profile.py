"""One user's learned habits on disk: a versioned JSON file, written atomically, locked.

The file holds the habit learner (its name, options and state, :mod:`intent.habits`), the
learned action preferences (which part–actions the user accepted, per group, and which
way they want each task done: :mod:`intent.preferences`) and the feedback history, one
record per time-step::

    {"format": "affordance-intent-profile", "version": 3, "revision": 7,
     "learner": {"name": "eq2", "options": {...}, "groups": {...}},
     "preferences": {"knife": [{"object": "knife", "part": "holdingPart",
                                "action": "grasp", "accepted": 3, "refused": 0}, ...,
                               {"task": "use", "object": "knife", "part": "holdingPart",
                                "action": "grasp", "accepted": 2, "refused": 0}, ...]},
     "history": [{"step": 1, "group": "knife", "task": "use", "priors": {"use": 0.9, ...},
                  "actions": [["knife", "holdingPart", "grasp"], ...]}]}

A record's ``actions`` are the part–actions of the accepted sequence (absent when the yes
named a task only); a preference entry with a ``task`` counts a way of that task. Older
files are read and migrated (:func:`migrate`), and the next save writes version 3:

* **version 1** (no ``preferences``, no ``actions``): learner and history as they are,
  preferences empty; it ranks exactly as it did;
* **version 2** (preferences per group only): learner, history and the group's
  acceptances as they are, each task's ways counted from the history's accepted sequences,
  and the group's refusals less those the history explains (version 2 counted one only at
  an answer of the same task that did without the part-action, which the ranking counts as
  a refusal of the way: :meth:`ActionPreferences.count_ways`). It ranks exactly as it did
  every scene whose tasks have one way each (every scene, on the stock rule base).

Guarantees:

* **never half-written** — a save writes a temporary file in the same directory, flushes and
  fsyncs it, renames it over the profile (atomic on POSIX) and fsyncs the directory. A process
  killed at any moment leaves the old or the new complete file, and an acknowledged
  :meth:`Profile.record` is on disk;
* **refused, untouched** — a file that is not JSON, not a profile (another ``format``), of a
  newer ``version`` or with malformed fields raises a one-line :class:`ProfileError` naming
  the path and the problem, and is never written;
* **one writer at a time** — every write holds an exclusive ``fcntl`` lock on
  ``<profile>.lock``; a second writer waits up to ``lock_timeout`` seconds, then gets a
  :class:`ProfileError`. Two processes recording into one profile lose nothing:
  :meth:`Profile.record` re-reads the file under the lock when another writer has saved
  since (the ``revision`` counter) and applies its time-step on top. Readers need no lock.

Not covered: a disk that lies about fsync, or a file system without ``flock`` (some NFS).
"""
from __future__ import annotations

import errno
import fcntl
import json
import os
import re
import stat
import tempfile
import time
from contextlib import contextmanager
from pathlib import Path
from typing import Mapping

from intent import inputs
from intent.errors import IntentError, ProfileError
from intent.habits import Learner, as_group, group_key, make_learner
from intent.messages import short_text, shorten
from intent.preferences import ActionPreferences, as_atom

FORMAT = "affordance-intent-profile"
VERSION = 3
#: The top-level fields a save writes; a file with any other is refused (see _parse).
FIELDS = ("format", "version", "revision", "learner", "preferences", "history")
#: The fields of a version-1 file (read and migrated, :func:`migrate`); version 2 has FIELDS.
FIELDS_V1 = ("format", "version", "revision", "learner", "history")
#: A profile grows by about 200 bytes a time-step: 64 MiB is some 300,000 steps.
MAX_PROFILE_BYTES = 64 * 1024 * 1024


class Profile:
    """A user's profile; use :meth:`open`, then :meth:`record` for each confirmed time-step."""

    def __init__(self, path: Path, learner: Learner, history: list[dict], revision: int,
                 lock_timeout: float, preferences: ActionPreferences | None = None):
        self._path = path
        self._learner = learner
        self._history = history
        self._revision = revision
        self.lock_timeout = lock_timeout
        self._preferences = preferences if preferences is not None else ActionPreferences()

    # --- opening ------------------------------------------------------------------------
    @classmethod
    def open(cls, path, learner: Learner | None = None, *, lock_timeout: float = 5.0) -> "Profile":
        """Load the profile at ``path``, or create it (with ``learner``, default
        :data:`intent.habits.DEFAULT_LEARNER`).

        ``learner`` only chooses the learner of a new profile; for an existing one it must be
        of the same name and options as the stored one (else :class:`ProfileError`), and the
        stored state is used.
        """
        path = Path(path)
        if not path.parent.is_dir():
            raise ProfileError(f"{path}: directory {path.parent} does not exist")
        if path.exists():
            profile = cls.load(path, lock_timeout=lock_timeout)
        else:
            profile = cls(path, learner if learner is not None else make_learner(), [], 0,
                          lock_timeout)
            with profile._locked():
                if path.exists():  # another process created it meanwhile
                    profile = cls.load(path, lock_timeout=lock_timeout)
                else:
                    profile._write()
                    return profile
        if learner is not None and _identity(learner) != _identity(profile.learner):
            raise ProfileError(f"{path}: holds learner {profile.learner.describe()}, "
                               f"not {learner.describe()}")
        return profile

    @classmethod
    def load(cls, path, *, lock_timeout: float = 5.0) -> "Profile":
        """Load an existing profile (no creation, no lock); :class:`ProfileError` if bad."""
        path = Path(path)
        learner, history, revision, preferences = _parse(path, _read(path))
        return cls(path, learner, history, revision, lock_timeout, preferences)

    # --- state --------------------------------------------------------------------------
    @property
    def path(self) -> Path:
        return self._path

    @property
    def learner(self) -> Learner:
        return self._learner

    @property
    def preferences(self) -> ActionPreferences:
        """The learned action preferences (which part–actions the user accepted)."""
        return self._preferences

    @property
    def history(self) -> tuple[dict, ...]:
        """The recorded time-steps, oldest first: ``{"step", "group", "task", "priors"}``
        and, when the yes named a sequence, its part–actions ``"actions"``."""
        return tuple(self._history)

    @property
    def revision(self) -> int:
        """How many times the file has been saved (the concurrency check)."""
        return self._revision

    def habits(self) -> dict:
        """``{(group, task): p}``: the learned probabilities, for the engine."""
        return self._learner.habits()

    # --- writing ------------------------------------------------------------------------
    def record(self, group, priors: Mapping[str, float], accepted: str, actions=(),
               refused=()) -> dict[str, float]:
        """One confirmed time-step: update the learner and the action preferences, append
        to the history, save.

        ``actions``: the part–actions of the accepted sequence; ``refused``: the part–action
        lists of same-task candidates refused before it (:meth:`ActionPreferences.update`).
        When it returns, the step is on disk. Returns the group's learned probabilities.
        """
        group = as_group(group)
        actions = [list(as_atom(a)) for a in actions]
        with self._locked():
            self._refresh()
            before = (self._learner.to_dict(), len(self._history), self._preferences.copy())
            try:
                probabilities = self._learner.update(group, priors, accepted)
                record = {"step": len(self._history) + 1, "group": group_key(group),
                          "task": accepted,
                          "priors": {t: float(p) for t, p in priors.items()}}
                if actions:
                    self._preferences.update(group, accepted, actions, refused)
                    record["actions"] = actions
                self._history.append(record)
                self._write()
            except BaseException:
                # memory must say what the file says: roll back, then take the file's state
                # in case the rename landed before the failure (e.g. in the directory fsync)
                self._learner = Learner.from_dict(before[0])
                del self._history[before[1]:]
                self._preferences = before[2]
                try:
                    self._refresh()
                except ProfileError:
                    pass
                raise
        return probabilities

    def save(self) -> None:
        """Write the current state (e.g. after changing :attr:`learner` directly).

        Refuses with :class:`ProfileError` if another writer saved since this profile was
        loaded, rather than overwrite what that writer recorded.
        """
        with self._locked():
            disk = self._disk_revision()
            if disk is not None and disk != self._revision:
                raise ProfileError(f"{self._path}: changed on disk by another writer (revision "
                                   f"{disk}, loaded {self._revision}); reopen it")
            self._write()

    def replay(self, learner: Learner) -> Learner:
        """Feed this profile's history, in order, to ``learner`` (e.g. another kind) and return it."""
        for r in self._history:
            learner.update(r["group"], r["priors"], r["task"])
        return learner

    # --- internals ----------------------------------------------------------------------
    def _to_json(self, revision: int) -> bytes:
        data = {"format": FORMAT, "version": VERSION, "revision": revision,
                "learner": self._learner.to_dict(),
                "preferences": self._preferences.to_dict(), "history": self._history}
        return (json.dumps(data, indent=1, allow_nan=False) + "\n").encode("utf-8")

    def _disk_revision(self) -> int | None:
        try:
            raw = _read(self._path)
        except ProfileError:
            if not self._path.exists():
                return None
            raise
        return _parse(self._path, raw)[2]

    def _refresh(self) -> None:
        # another writer saved since we loaded: take its state before adding ours
        if not self._path.exists():
            return
        learner, history, revision, preferences = _parse(self._path, _read(self._path))
        if revision != self._revision:
            self._learner, self._history, self._revision = learner, history, revision
            self._preferences = preferences

    def _write(self) -> None:
        revision = self._revision + 1
        try:
            data = self._to_json(revision)
        except (TypeError, ValueError) as exc:
            raise ProfileError(f"{self._path}: state not serialisable ({exc})") from None
        _remove_stale_temporaries(self._path)
        try:
            _atomic_write(self._path, data)
        except OSError as exc:
            raise ProfileError(f"{self._path}: cannot write ({exc.strerror or exc})") from None
        self._revision = revision

    @contextmanager
    def _locked(self):
        # beside the file itself (a symlink's target): every name of one profile shares a lock
        target = _target(self._path)
        lock_path = target.with_name(target.name + ".lock")
        try:
            fd = os.open(lock_path, os.O_RDWR | os.O_CREAT, 0o600)
        except OSError as exc:
            raise ProfileError(f"{self._path}: cannot open lock {lock_path} "
                               f"({exc.strerror or exc})") from None
        try:
            deadline = time.monotonic() + self.lock_timeout
            while True:
                try:
                    fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
                    break
                except OSError as exc:
                    if exc.errno not in (errno.EAGAIN, errno.EACCES, errno.EWOULDBLOCK):
                        raise ProfileError(f"{self._path}: cannot lock ({exc.strerror})") from None
                    if time.monotonic() >= deadline:
                        holder = _lock_holder(fd)
                        raise ProfileError(f"{self._path}: locked by another writer{holder} for "
                                           f"more than {self.lock_timeout:g} s") from None
                    time.sleep(0.01)
            try:
                try:  # who holds the lock, for the message of a writer that waits in vain
                    os.ftruncate(fd, 0)
                    os.pwrite(fd, f"{os.getpid()}\n".encode(), 0)
                except OSError:
                    pass  # a full disk: the lock holds without the pid
                yield
            finally:
                fcntl.flock(fd, fcntl.LOCK_UN)
        finally:
            os.close(fd)


def _identity(learner: Learner) -> tuple:
    d = learner.to_dict()
    return d["name"], json.dumps(d["options"], sort_keys=True)


def _lock_holder(fd: int) -> str:
    try:
        pid = os.pread(fd, 32, 0).decode().strip()
    except (OSError, UnicodeDecodeError):
        return ""
    return f" (pid {pid})" if pid.isdigit() else ""


def _read(path: Path) -> bytes:
    # a FIFO, device or directory is refused without blocking; the size is bounded
    return inputs.read_bytes(path, what="profile", error=ProfileError,
                             max_bytes=MAX_PROFILE_BYTES)


def migrate(data: dict) -> dict:
    """An older profile's content as version 3 (module docstring): version 1 gets empty
    preferences; version 2 keeps its per-group acceptances and gets its ways from its
    history. Expects the fields :func:`_parse` checks; a version-3 content is returned
    unchanged."""
    if data.get("version") not in (1, 2):
        return data
    return {**data, "version": VERSION, "preferences": _preferences(data).to_dict()}


def _preferences(data: dict) -> ActionPreferences:
    """The action preferences of a profile's content of any version, as version 3 has them
    (:func:`migrate`); IntentError naming the bad field."""
    version = data.get("version")
    if version == 1:
        return ActionPreferences()
    if version == 2:
        return ActionPreferences.from_dict(data["preferences"], version=2).count_ways(
            data["history"])
    return ActionPreferences.from_dict(data["preferences"]).count_answers(data["history"])


def _parse(path: Path, raw: bytes) -> tuple[Learner, list[dict], int, ActionPreferences]:
    """Validate a profile file's bytes; every refusal is one line naming ``path``.

    Unknown top-level fields are refused, not kept or dropped: this program writes every
    field of its version, so one it does not know is a hand edit, a typo or another tool's,
    and a newer program's fields come with a newer ``version`` (refused by name above). A
    version-1 file is checked against version 1's fields, then migrated.
    """
    untouched = "left untouched"
    name = inputs.show_path(path)

    def corrupt(message: str) -> ProfileError:
        return ProfileError(f"{message}; {untouched}")

    text = inputs.decode(raw, name, what="profile", error=corrupt)
    data = inputs.parse_json(text, name, error=corrupt)
    if not isinstance(data, dict) or data.get("format") != FORMAT:
        found = data.get("format") if isinstance(data, dict) else type(data).__name__
        raise ProfileError(f"{name}: not a profile of this program (format {shorten(found)}, "
                           f"expected {FORMAT!r}); {untouched}")
    version = data.get("version")
    if not isinstance(version, int) or isinstance(version, bool) or version < 1:
        raise ProfileError(f"{name}: corrupt profile (version {shorten(version)}); {untouched}")
    if version > VERSION:
        raise ProfileError(f"{name}: profile version {version} is newer than this program "
                           f"reads (up to {VERSION}); {untouched}")
    fields = FIELDS_V1 if version == 1 else FIELDS
    unknown = [key for key in data if key not in fields]
    if unknown:
        raise ProfileError(f"{name}: unknown field {shorten(unknown[0])} (a version {version} "
                           f"profile has {', '.join(fields)}); {untouched}")
    revision = data.get("revision")
    if not isinstance(revision, int) or isinstance(revision, bool) or revision < 0:
        raise ProfileError(f"{name}: corrupt profile (field revision: {shorten(revision)}); "
                           f"{untouched}")
    problem = _learner_problem(data.get("learner"))
    if problem:
        raise ProfileError(f"{name}: corrupt profile (field learner{problem}); {untouched}")
    try:
        learner = Learner.from_dict(data.get("learner"))
    except IntentError as exc:
        raise ProfileError(f"{name}: corrupt profile (field {short_text(str(exc), 200)}); "
                           f"{untouched}") from None
    except (TypeError, ValueError, KeyError, AttributeError, OverflowError) as exc:
        # the learners' state formats are theirs (intent.habits); whatever a malformed state
        # trips there is still the file's fault, and is reported as such
        raise ProfileError(f"{name}: corrupt profile (field learner: unreadable state, "
                           f"{type(exc).__name__}); {untouched}") from None
    history = data.get("history")
    if not isinstance(history, list):
        raise ProfileError(f"{name}: corrupt profile (field history: expected a list); "
                           f"{untouched}")
    for i, r in enumerate(history):
        problem = _record_problem(r, i)
        if problem:
            raise ProfileError(f"{name}: corrupt profile (field history[{i}]{problem}); "
                               f"{untouched}")
    if version > 1 and "preferences" not in data:
        raise ProfileError(f"{name}: corrupt profile (field preferences: missing); {untouched}")
    try:
        preferences = _preferences(data)
    except IntentError as exc:
        raise ProfileError(f"{name}: corrupt profile (field {short_text(str(exc), 200)}); "
                           f"{untouched}") from None
    return learner, history, revision, preferences


def _learner_problem(d) -> str:
    """The types :meth:`Learner.from_dict` relies on before it looks a name up."""
    if not isinstance(d, dict):
        return ": expected an object with name, options, groups"
    if not isinstance(d.get("name"), str):
        return f".name: expected a learner name, got {shorten(d.get('name'))}"
    for key in ("options", "groups"):
        if key in d and not isinstance(d[key], dict):
            return f".{key}: expected an object, got {shorten(d[key])}"
    for key, g in d.get("groups", {}).items():
        if not isinstance(g, dict) or not isinstance(g.get("tasks"), dict):
            return f".groups.{short_text(key, 40)}: expected an object with tasks"
    return ""


def _record_problem(r, i: int) -> str:
    if not isinstance(r, dict):
        return ": expected an object"
    step = r.get("step")
    if not isinstance(step, int) or isinstance(step, bool) or step != i + 1:
        return f".step: expected {i + 1}, got {shorten(step)}"
    group = r.get("group")
    try:
        if not isinstance(group, (str, list)):   # as_group takes any iterable of names
            raise TypeError
        as_group(group)
    except (IntentError, TypeError):
        return f".group: expected a group name, got {shorten(group)}"
    priors = r.get("priors")
    if not isinstance(priors, dict) or not all(
            isinstance(v, (int, float)) and not isinstance(v, bool) and 0 <= v <= 1
            for v in priors.values()):
        return ".priors: expected {task: probability in [0, 1]}"
    task = r.get("task")
    if not isinstance(task, str):
        return f".task: expected a task name, got {shorten(task)}"
    if task not in priors:
        return f".task: {shorten(task)} is not among its priors"
    if "actions" in r:
        actions = r["actions"]
        if not isinstance(actions, list) or not all(
                isinstance(a, list) and len(a) == 3 and all(isinstance(n, str) and n for n in a)
                for a in actions):
            return ".actions: expected a list of [object, part, action]"
    return ""


def _target(path: Path) -> Path:
    """The file a save replaces: ``path`` itself, or the file its symlink(s) lead to, so a
    profile linked into a synced folder is updated there and the link stays a link."""
    return Path(os.path.realpath(path))


def _atomic_write(path: Path, data: bytes) -> None:
    """Replace the profile at ``path`` (through symlinks: their target) by ``data``, whole.

    A temporary file in the target's directory gets all of ``data`` (``os.write`` until
    done) and an fsync, then is renamed over the target (atomic on POSIX) and the directory
    is fsynced. A failure before the rename (a full disk, say) removes the temporary file
    and leaves the profile as it was.

    The rename needs only the directory's permission, so the file's own is checked first:
    a profile without write permission (no write bit, even for root, or not writable by
    this user) is refused with ``PermissionError``, as is a file with other hard links (the
    rename would leave them the old content). The new file gets the old one's mode bits
    and, where this user may set them, its owner and group.
    """
    target = _target(path)
    try:
        st = os.stat(target)
    except FileNotFoundError:
        st = None
    if st is not None:
        mode = stat.S_IMODE(st.st_mode)
        if not stat.S_ISREG(st.st_mode):
            raise OSError(errno.EINVAL, "not a regular file")
        if not mode & 0o222 or not os.access(target, os.W_OK):
            raise PermissionError(errno.EACCES, f"the file is read-only, mode {mode:04o}")
        if st.st_nlink > 1:
            raise OSError(errno.EMLINK, f"the file has {st.st_nlink} hard links; a save "
                                        "would leave the others the old content (use a symlink)")
    fd, tmp = tempfile.mkstemp(prefix=f".{target.name}.", suffix=".tmp", dir=target.parent)
    try:
        # a user's habits are personal: private by default
        os.fchmod(fd, stat.S_IMODE(st.st_mode) & 0o777 if st is not None else 0o600)
        if st is not None and (st.st_uid, st.st_gid) != os.fstat(fd)[4:6]:
            try:
                os.fchown(fd, st.st_uid, st.st_gid)
            except PermissionError:
                pass  # only root may give a file away: it stays this user's
        view = memoryview(data)
        while view:
            view = view[os.write(fd, view):]
        os.fsync(fd)
        os.close(fd)
        fd = -1
        os.replace(tmp, target)
    except BaseException:
        if fd >= 0:
            os.close(fd)
        try:
            os.unlink(tmp)
        except OSError:
            pass
        raise
    dir_fd = os.open(target.parent, os.O_RDONLY | getattr(os, "O_DIRECTORY", 0))
    try:
        os.fsync(dir_fd)
    finally:
        os.close(dir_fd)


def _remove_stale_temporaries(path: Path) -> None:
    # Called with the lock held: only the lock holder writes this profile's temporaries, so
    # any left over belong to a writer that was killed mid-save. Matched exactly (mkstemp's
    # 8 random characters), never as a glob: the temporaries of "a*.json" or of "ab" are
    # not those of "ab.json".
    target = _target(path)
    own = re.compile(re.escape(f".{target.name}.") + r"[a-z0-9_]{8}" + re.escape(".tmp"))
    try:
        names = os.listdir(target.parent)
    except OSError:
        return
    for name in names:
        if own.fullmatch(name):
            try:
                os.unlink(target.parent / name)
            except OSError:
                pass
