"""One run at a time on a long job's output: a lock file that holds the host and pid of the run writing it.

A job whose output is an append-only log (a dataset folder, a benchmark's ``<out>.trials.jsonl``) resumes by
skipping the rows already logged; two runs at once would both run the rows neither has logged yet, and log them
twice. :func:`hold_run_lock` takes the lock for the life of a ``with`` block: a second run is refused while the
first lives; the lock of a run that was killed (its process gone, on this host) is taken over; a lock from
another host is refused with how to clear it.
"""

from __future__ import annotations

import os
import socket
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

from sim.errors import SimError

__all__ = ["RunLockError", "acquire_run_lock", "hold_run_lock"]


class RunLockError(SimError):
    """Another live run holds the lock of this output."""


def acquire_run_lock(path: Path, busy: str) -> Path:
    """Write this process's host and pid to ``path``, or raise :class:`RunLockError` where a live run holds it.
    ``busy`` names the output and why a second run must wait (the error's first sentence)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    me = f"{socket.gethostname()} {os.getpid()}"
    for _ in range(2):
        try:
            fd = os.open(path, os.O_CREAT | os.O_EXCL | os.O_WRONLY)
        except FileExistsError:
            host, _, pid = path.read_text().strip().partition(" ")
            if host == socket.gethostname() and pid.isdigit() and not _alive(int(pid)):
                path.unlink(missing_ok=True)  # a run that was killed: its lock is stale
                continue
            raise RunLockError(
                f"{busy}: process {pid or '?'} on {host or '?'} holds the lock {path}. Wait for that run or stop "
                f"it; if that run is gone, delete {path}"
            ) from None
        with os.fdopen(fd, "w") as f:
            f.write(me)
        return path
    raise RunLockError(f"could not take the lock {path}: another run took it first")


@contextmanager
def hold_run_lock(path: Path, busy: str) -> Iterator[Path]:
    """Hold the lock ``path`` (:func:`acquire_run_lock`) for the ``with`` block; released however it ends."""
    lock = acquire_run_lock(path, busy)
    try:
        yield lock
    finally:
        lock.unlink(missing_ok=True)


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:  # another user's live process
        return True
    return True
