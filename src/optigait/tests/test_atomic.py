"""Atomic folders and their locks: a kill -9 mid-save leaves a temporary whose owner can be
told, cleared by the next write of that target; folders get a plain mkdir's mode; one writer
per target."""

import os
import signal
import socket
import stat

import pytest

from optigait.atomic import atomic_folder, clear_stale_temporaries
from optigait.locks import FolderBusy, lock_path, target_lock
from optigait.tests.holders import held_elsewhere


def killed_during_save(target) -> None:
    """A child process that dies by SIGKILL inside atomic_folder, its temporary half filled."""
    pid = os.fork()
    if pid == 0:  # the child: nothing but the save and its death
        try:
            with atomic_folder(target) as tmp:
                (tmp / "half.csv").write_text("1,2\n")
                os.kill(os.getpid(), signal.SIGKILL)
        finally:
            os._exit(1)
    _, status = os.waitpid(pid, 0)
    assert os.WIFSIGNALED(status) and os.WTERMSIG(status) == signal.SIGKILL


def hidden(folder) -> list[str]:
    return sorted(p.name for p in folder.iterdir() if p.name.startswith("."))


def test_a_killed_saves_temporary_names_its_owner_and_is_cleared_by_the_next_write(tmp_path):
    target = tmp_path / "term"
    killed_during_save(target)
    lock, tmp = hidden(tmp_path)  # its lock file stays too, unlocked: the kernel let go of the lock
    assert lock == ".term.lock" and tmp.startswith(f".term.tmp-{socket.gethostname()}-"), tmp
    with atomic_folder(target) as tmp:
        (tmp / "whole.csv").write_text("1,2\n")
    assert hidden(tmp_path) == [] and [p.name for p in target.iterdir()] == ["whole.csv"]


def test_temporaries_of_live_or_other_machines_processes_are_kept(tmp_path):
    live = tmp_path / f".term.tmp-{socket.gethostname()}-{os.getpid()}-0123abcd"
    elsewhere = tmp_path / f".term.tmp-another-host-1-0123abcd"
    other_target = tmp_path / f".term2.tmp-{socket.gethostname()}-999999999-0123abcd"
    for folder in (live, elsewhere, other_target):
        folder.mkdir()
    assert clear_stale_temporaries(tmp_path / "term") == []
    assert hidden(tmp_path) == sorted(p.name for p in (live, elsewhere, other_target))


@pytest.mark.parametrize("umask", [0o022, 0o027, 0o002])
def test_a_result_folder_gets_the_mode_of_a_plain_mkdir(tmp_path, umask):
    old = os.umask(umask)
    try:
        (tmp_path / "plain").mkdir()
        with atomic_folder(tmp_path / "result") as tmp:
            (tmp / "a.csv").write_text("")
    finally:
        os.umask(old)
    mode = lambda name: stat.S_IMODE((tmp_path / name).stat().st_mode)  # noqa: E731
    assert mode("result") == mode("plain") == 0o777 & ~umask


def test_a_lock_is_refused_to_another_holder_and_reentrant_for_its_own(tmp_path):
    target, entered = tmp_path / "out", []
    with held_elsewhere(target):
        with pytest.raises(FolderBusy, match=f"another optigait process \\(pid {os.getpid()}\\) is writing '{target}' now"):
            with target_lock(target):
                entered.append(True)
    assert entered == [] and not lock_path(target).exists()
    with target_lock(target), target_lock(target):  # the command line's hold, then save's
        assert lock_path(target).exists()
    assert not lock_path(target).exists()


def test_a_folder_is_written_where_its_parents_are_still_missing(tmp_path):
    with atomic_folder(tmp_path / "study" / "solves" / "J2") as tmp:
        (tmp / "a.csv").write_text("")
    assert [p.name for p in (tmp_path / "study" / "solves").iterdir()] == ["J2"]  # no lock file or temporary left


def test_a_save_through_a_link_writes_where_it_points_and_keeps_the_link(tmp_path):
    real, link = tmp_path / "real", tmp_path / "link"
    real.mkdir()
    (real / "solution.json").write_text("{}\n")
    link.symlink_to(real)
    with atomic_folder(link) as tmp:
        (tmp / "new.csv").write_text("1,2\n")
    assert link.is_symlink() and [p.name for p in real.iterdir()] == ["new.csv"]
    assert sorted(p.name for p in tmp_path.iterdir()) == ["link", "real"]  # no ".link.old-..." left


def test_a_file_where_an_own_folder_goes_is_replaced_without_a_leftover(tmp_path):
    entry = tmp_path / "entry"  # a broken cache entry: a file, replaced whatever it holds
    entry.write_text("not a folder\n")
    with atomic_folder(entry) as tmp:
        (tmp / "solution.json").write_text("{}\n")
    assert [p.name for p in entry.iterdir()] == ["solution.json"] and [p.name for p in tmp_path.iterdir()] == ["entry"]
