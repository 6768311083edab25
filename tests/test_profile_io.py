"""How a profile save meets the file system: a full disk, permissions, owners, symlinks,
other profiles' temporary files, unknown fields. The OS is failed at its boundary
(``os.write``, ``os.fsync``) or for real on a tiny tmpfs where this machine lets us mount."""
from __future__ import annotations

import errno
import json
import os
import subprocess
import sys

import pytest

from intent.errors import ProfileError
from intent.profile import FIELDS, Profile

PRIORS = {"use": 0.9, "pass": 0.8, "grasp": 0.6}


def recorded(path, *tasks) -> Profile:
    profile = Profile.open(path)
    for task in tasks:
        profile.record("knife", PRIORS, task)
    return profile


def temporaries(folder) -> list[str]:
    return sorted(p for p in os.listdir(folder) if p.endswith(".tmp"))


def assert_one_line(exc_info, *parts):
    text = str(exc_info.value)
    assert "\n" not in text and len(text) < 400, text
    for part in parts:
        assert part in text, (part, text)


# --- a full disk ----------------------------------------------------------------------------

@pytest.mark.parametrize("call", ["write", "fsync"])
def test_a_disk_full_save_is_one_line_and_the_profile_is_unchanged(tmp_path, monkeypatch, call):
    path = tmp_path / "me.json"
    profile = recorded(path, "use")
    before, listing = path.read_bytes(), sorted(os.listdir(tmp_path))
    real = getattr(os, call)
    calls = []

    def full(fd, *args):
        calls.append(fd)
        if len(calls) > 1 or call == "fsync":     # a partial first write, then nothing fits
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))
        return real(fd, args[0][:10]) if call == "write" else real(fd)

    monkeypatch.setattr(os, call, full)
    with pytest.raises(ProfileError) as info:
        profile.record("knife", PRIORS, "pass")
    monkeypatch.setattr(os, call, real)
    assert_one_line(info, "me.json", "No space left on device")
    assert path.read_bytes() == before and sorted(os.listdir(tmp_path)) == listing
    assert [r["task"] for r in profile.history] == ["use"]       # memory follows the disk
    profile.record("knife", PRIORS, "grasp")                     # room again: saves
    assert [r["task"] for r in Profile.load(path).history] == ["use", "grasp"]


def test_partial_writes_are_completed(tmp_path, monkeypatch):
    path = tmp_path / "me.json"
    profile = recorded(path)
    real = os.write
    monkeypatch.setattr(os, "write", lambda fd, data: real(fd, bytes(data[:7])))
    profile.record("knife", PRIORS, "use")
    monkeypatch.setattr(os, "write", real)
    assert [r["task"] for r in Profile.load(path).history] == ["use"]


TINY_DISK = """
import sys
from intent.profile import FIELDS, Profile
from intent.errors import ProfileError
profile = Profile.open(sys.argv[1])
priors = {"use": 0.9, "pass": 0.8, "grasp": 0.6}
n = 0
try:
    while True:
        profile.record("knife", priors, "use")
        n += 1
except ProfileError as exc:
    print(n)
    print(exc)
"""


def test_a_real_full_disk_leaves_the_last_good_profile(tmp_path):
    """A 64 KiB tmpfs filled by saves: the save that does not fit fails, the profile on
    disk is the last complete one. Needs permission to mount (root in the CI container)."""
    mount = tmp_path / "tiny"
    mount.mkdir()
    if subprocess.run(["mount", "-t", "tmpfs", "-o", "size=64k", "tmpfs", str(mount)],
                      capture_output=True).returncode != 0:
        pytest.skip("cannot mount a tmpfs here")
    try:
        path = mount / "me.json"
        out = subprocess.run([sys.executable, "-c", TINY_DISK, str(path)], capture_output=True,
                             text=True, timeout=120)
        assert out.returncode == 0, out.stderr
        saved, message = out.stdout.strip().split("\n")
        assert "No space left on device" in message and "me.json" in message
        on_disk = Profile.load(path)
        assert len(on_disk.history) == int(saved) > 10
        assert temporaries(mount) == []
    finally:
        subprocess.run(["umount", str(mount)], check=True)


# --- permissions, owners, links --------------------------------------------------------

def test_a_read_only_profile_is_refused_even_for_root(tmp_path):
    path = tmp_path / "me.json"
    profile = recorded(path, "use")
    path.chmod(0o400)
    before, inode = path.read_bytes(), os.stat(path).st_ino
    with pytest.raises(ProfileError) as info:
        profile.record("knife", PRIORS, "pass")
    assert_one_line(info, "me.json", "read-only, mode 0400")
    assert path.read_bytes() == before and os.stat(path).st_ino == inode
    assert temporaries(tmp_path) == []
    path.chmod(0o600)
    profile.record("knife", PRIORS, "pass")


def test_a_save_keeps_the_mode_and_the_owner(tmp_path):
    path = tmp_path / "me.json"
    recorded(path)
    path.chmod(0o640)
    if os.geteuid() == 0:
        os.chown(path, 4321, 4322)
    Profile.open(path).record("knife", PRIORS, "use")
    st = os.stat(path)
    assert st.st_mode & 0o777 == 0o640
    if os.geteuid() == 0:
        assert (st.st_uid, st.st_gid) == (4321, 4322)


def test_a_dangling_symlink_creates_its_target(tmp_path):
    target_dir = tmp_path / "synced"
    target_dir.mkdir()
    link = tmp_path / "me.json"
    link.symlink_to(target_dir / "me.json")
    recorded(link, "use")
    assert link.is_symlink() and len(Profile.load(target_dir / "me.json").history) == 1
    assert sorted(os.listdir(target_dir)) == ["me.json", "me.json.lock"]


def test_two_links_to_one_profile_share_its_lock(tmp_path):
    target = tmp_path / "real.json"
    recorded(target)
    (tmp_path / "a.json").symlink_to(target)
    (tmp_path / "b.json").symlink_to(target)
    first, second = Profile.open(tmp_path / "a.json"), Profile.open(tmp_path / "b.json")
    first.record("knife", PRIORS, "use")
    second.record("knife", PRIORS, "pass")     # re-reads under the shared lock: merges
    assert [r["task"] for r in Profile.load(target).history] == ["use", "pass"]


# --- temporary files ------------------------------------------------------------------

def test_cleanup_removes_only_the_profiles_own_temporaries(tmp_path):
    # "a*" is a legal file name; as a glob it matched the temporaries of "ab.json"
    others = [".ab.json.k3j4h5g6.tmp", ".a.json.abcdefgh.tmp", ".a*.json.toolong12.tmp",
              ".a*.json.x.tmp", ".a*.json.abcdefgh.tmp.keep"]
    for name in others:
        (tmp_path / name).write_text("another writer's")
    stale = tmp_path / ".a*.json.zz9_ab12.tmp"          # a killed writer of a*.json
    stale.write_text("{")
    recorded(tmp_path / "a*.json", "use")
    assert not stale.exists()
    assert all((tmp_path / name).read_text() == "another writer's" for name in others)


# --- fields -------------------------------------------------------------------------------

def test_unknown_top_level_fields_are_refused_and_kept_on_disk(tmp_path):
    path = tmp_path / "me.json"
    recorded(path, "use")
    data = json.loads(path.read_text())
    data["note"] = "synced from the tablet"
    path.write_text(json.dumps(data))
    before = path.read_bytes()
    with pytest.raises(ProfileError) as info:
        Profile.open(path)
    assert_one_line(info, "me.json", "unknown field 'note'", "untouched")
    assert path.read_bytes() == before


def test_a_save_writes_exactly_the_known_fields(tmp_path):
    # a field added to the format must be added to FIELDS, or its own files are refused
    path = tmp_path / "me.json"
    recorded(path, "use")
    assert tuple(json.loads(path.read_text())) == FIELDS


def test_a_history_record_keeps_fields_it_does_not_know(tmp_path):
    path = tmp_path / "me.json"
    recorded(path, "use")
    data = json.loads(path.read_text())
    data["history"][0]["where"] = "kitchen"
    path.write_text(json.dumps(data))
    Profile.open(path).record("knife", PRIORS, "pass")
    assert Profile.load(path).history[0]["where"] == "kitchen"


def test_a_lock_file_that_cannot_take_the_pid_still_locks(tmp_path, monkeypatch):
    path = tmp_path / "me.json"
    profile = recorded(path)

    def full(fd, data, offset):
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))

    monkeypatch.setattr(os, "pwrite", full)
    profile.record("knife", PRIORS, "use")
    monkeypatch.undo()
    assert len(Profile.load(path).history) == 1


def test_a_long_run_of_one_task_keeps_p_a_probability_and_the_profile_readable(tmp_path):
    # 939 "use" in a row gave Eq. 2's p = 1.0000000000000002, and the saved profile was refused
    from intent.habits import Eq2Learner
    learner = Eq2Learner()
    for _ in range(1000):
        learner.update("knife", PRIORS, "use")
    assert learner.probabilities("knife")["use"] <= 1.0
    path = tmp_path / "me.json"
    Profile.open(path, learner=Eq2Learner()).record("knife", PRIORS, "use")
    data = json.loads(path.read_text())
    data["learner"]["groups"]["knife"]["tasks"]["use"]["p"] = 1.0000000000000002
    path.write_text(json.dumps(data))
    assert Profile.load(path).habits()[(("knife",), "use")] == 1.0
