"""Where dataset scenes run: the engines behind ``grasp-opt dataset --engine``.

An engine maps one picklable job function over a list of job arguments and yields the results as they
finish (in completion order); :func:`sim.dataset.generate_dataset` logs each result, prints the progress
line and resumes through the trial log, whatever the engine, so both engines write the same shards, resume
the same way and show the same progress. Each scene's labels depend only on its seeds (the job seeds its
own generators), never on which worker runs it or in which order, so the engines give the same labels.

- ``local`` (default): a ``spawn`` process pool on this machine (``workers`` processes; 1 runs in-process).
  The pool starts on entering the ``with`` block, and its workers ignore SIGINT: a Ctrl-C in the terminal
  (sent to the whole process group) interrupts the parent alone, which leaves the ``with`` block with the
  KeyboardInterrupt and stops the workers (:meth:`DatasetEngine.abort`) instead of waiting for their scenes.
- ``ray``: Ray tasks, one CPU each. Without an ``address`` a local Ray instance is started with ``workers``
  CPUs (and shut down at the end); with an ``address`` (``auto`` or ``HOST:PORT`` of a running head node,
  ``ray start --head``) the tasks are spread over the cluster. If Ray is already initialised in this process
  (a notebook, a test) that instance is used and left running. Every node needs grasp-opt installed and the
  output folder mounted at the same path: each task writes its scene's shard itself.
"""

from __future__ import annotations

import signal
import threading
from abc import ABC, abstractmethod
from collections.abc import Callable, Iterator, Sequence
from multiprocessing import get_context

from sim.errors import SimError

__all__ = ["ENGINES", "DatasetEngine", "LocalEngine", "RayEngine", "make_engine"]

RAY_INSTALL_HINT = 'pip install "grasp-opt[ray]"  (or pip install "ray>=2.9")'


class DatasetEngine(ABC):
    """Runs jobs and yields their results as they finish. Use as a context manager (``close`` frees it)."""

    name: str = ""

    @abstractmethod
    def map_unordered(self, fn: Callable, jobs: Sequence) -> Iterator:
        """``fn(job)`` for every job, results in completion order; a job's exception is raised here."""

    @abstractmethod
    def describe(self) -> str:
        """One line for the progress output: where the jobs run."""

    def close(self) -> None:  # noqa: B027  (engines without workers to release need not override it)
        """Release the workers (idempotent)."""

    def abort(self) -> None:
        """Stop the workers now, dropping the jobs in flight (an error or an interrupt); idempotent."""
        self.close()

    def __enter__(self) -> DatasetEngine:
        return self

    def __exit__(self, exc_type, *exc) -> None:
        if exc_type is None:
            self.close()
        else:
            self.abort()


def _ignore_sigint() -> None:
    """A worker's initializer: Ctrl-C is the parent's to handle (it stops the workers)."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)


class LocalEngine(DatasetEngine):
    """A ``spawn`` process pool of ``workers`` processes on this machine (in-process for one worker)."""

    name = "local"

    def __init__(self, workers: int = 2):
        if workers < 1:
            raise SimError(f"workers must be at least 1; got {workers}")
        self.workers = workers
        self._pool = None

    def describe(self) -> str:
        return f"local engine, {self.workers} process{'es' if self.workers > 1 else ''}"

    def __enter__(self) -> LocalEngine:
        if self.workers > 1:  # the pool starts here, before the caller says it runs: a Ctrl-C from then on stops it
            self._start(self.workers)
        return self

    def _start(self, n: int) -> None:
        # the workers start with SIGINT ignored (an ignored signal stays ignored across exec, so a Ctrl-C
        # while they import finds them deaf too); the initializer keeps it so in a respawned one
        main = threading.current_thread() is threading.main_thread()  # only the main thread sets handlers
        previous = signal.signal(signal.SIGINT, signal.SIG_IGN) if main else None
        try:
            self._pool = get_context("spawn").Pool(n, initializer=_ignore_sigint)
        finally:
            if main:
                signal.signal(signal.SIGINT, previous)

    def map_unordered(self, fn: Callable, jobs: Sequence) -> Iterator:
        jobs = list(jobs)
        n = min(self.workers, len(jobs) or 1)
        if self._pool is None and n == 1:
            yield from map(fn, jobs)
            return
        if self._pool is None:
            self._start(n)
        yield from self._pool.imap_unordered(fn, jobs)

    def close(self) -> None:
        if self._pool is not None:
            self._pool.close()
            self._pool.join()
            self._pool = None

    def abort(self) -> None:
        if self._pool is not None:
            self._pool.terminate()
            self._pool.join()
            self._pool = None


class RayEngine(DatasetEngine):
    """Ray tasks of one CPU each, on a local instance (``address=None``) or a running cluster."""

    name = "ray"

    def __init__(self, workers: int = 2, address: str | None = None):
        try:
            import ray
        except ImportError as exc:
            raise SimError(
                f"--engine ray needs Ray, which is not installed in this environment: {RAY_INSTALL_HINT}; "
                "or run with --engine local"
            ) from exc
        self._ray = ray
        self.address = address
        self._owns = False
        if not ray.is_initialized():
            kwargs = {"include_dashboard": False, "log_to_driver": True}
            if address:
                kwargs["address"] = address
            else:
                kwargs["num_cpus"] = max(1, workers)
            try:
                ray.init(**kwargs)
            except ConnectionError as exc:
                raise SimError(
                    f"cannot join the Ray cluster at --address {address!r} ({exc}); start its head node with "
                    "`ray start --head` and pass the address it prints (or 'auto' on a cluster node)"
                ) from exc
            self._owns = True
        self.cpus = int(ray.cluster_resources().get("CPU", 0))

    def describe(self) -> str:
        where = f"cluster at {self.address}" if self.address else "local instance"
        return f"ray engine, {where}, {self.cpus} CPUs"

    def map_unordered(self, fn: Callable, jobs: Sequence) -> Iterator:
        ray = self._ray
        remote = ray.remote(num_cpus=1, max_retries=0)(fn)
        self._pending = [remote.remote(job) for job in jobs]
        try:
            while self._pending:
                ready, self._pending = ray.wait(self._pending, num_returns=1)
                try:
                    result = ray.get(ready[0])
                except ray.exceptions.RayTaskError as exc:  # the job's own error, as the local engine raises it
                    cause = getattr(exc, "cause", None)
                    if isinstance(cause, Exception):
                        raise cause from exc
                    raise
                yield result
        finally:
            self._cancel()

    def _cancel(self) -> None:
        """An error or an interrupt: leave no scene queued or running on the cluster."""
        for ref in getattr(self, "_pending", []):
            self._ray.cancel(ref, force=True)
        self._pending = []

    def close(self) -> None:
        if self._ray.is_initialized():
            self._cancel()
        if self._owns and self._ray.is_initialized():
            self._ray.shutdown()
        self._owns = False


ENGINES: dict[str, type[DatasetEngine]] = {"local": LocalEngine, "ray": RayEngine}


def make_engine(name: str, workers: int = 2, address: str | None = None) -> DatasetEngine:
    """The engine called ``name`` (see :data:`ENGINES`); ``address`` is for ``ray`` only."""
    if name not in ENGINES:
        raise SimError(f"unknown dataset engine {name!r}; known: {', '.join(ENGINES)}")
    if name == "local":
        if address:
            raise SimError("--address joins a Ray cluster: use it with --engine ray")
        return LocalEngine(workers)
    return RayEngine(workers, address)
