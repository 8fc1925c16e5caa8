"""Running tasks through a :mod:`concurrent.futures` executor: a local process pool, or a Dask
cluster through ``Client.get_executor()``; the same code drives both.

A task that raises (its worker died, the cluster lost it) is submitted again, up to
:data:`MAX_ATTEMPTS` times; then its cases are tried one by one, as many times each, so that a
case that kills its worker fails alone, as a row of class ``error``.
"""

from __future__ import annotations

import os
import signal
from collections import deque
from collections.abc import Callable
from concurrent.futures import FIRST_COMPLETED, Executor, Future, wait
from concurrent.futures.process import BrokenProcessPool
from typing import Any

from ..config.errors import ConfigError

#: Times a task is submitted before its cases are run one by one.
MAX_ATTEMPTS = 3


def _init_worker() -> None:
    """Worker processes leave Ctrl-C to the parent, which stops them."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)


def default_workers() -> int:
    """One worker per core this process may use."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # not on Linux
        return max(1, os.cpu_count() or 1)


class Pool:
    """An executor that can be replaced when it breaks (a local pool whose worker died), and
    how many tasks it runs at once."""

    def __init__(self, workers: int | None = None, scheduler: str | None = None):
        self.scheduler = scheduler
        self.client: Any = None
        if scheduler is not None:
            self.client = _client(scheduler)
            self.slots = max(1, sum(self.client.nthreads().values()))
        else:
            self.slots = workers or default_workers()
        self.executor = self._new()

    def _new(self) -> Executor:
        if self.client is not None:
            return self.client.get_executor(pure=False)
        import multiprocessing
        from concurrent.futures import ProcessPoolExecutor

        methods = multiprocessing.get_all_start_methods()
        context = multiprocessing.get_context("fork" if "fork" in methods else "spawn")
        return ProcessPoolExecutor(max_workers=self.slots, mp_context=context,
                                   initializer=_init_worker)

    def renew(self) -> None:
        """Replace a broken local pool."""
        self._shutdown(cancel=True)
        self.executor = self._new()

    def _shutdown(self, cancel: bool) -> None:
        if self.client is not None:  # Dask's executor: cancels what has not finished
            self.executor.shutdown(wait=not cancel)
        else:
            self.executor.shutdown(wait=not cancel, cancel_futures=cancel)

    def close(self, cancel: bool = False) -> None:
        """Stop the executor (cancelling what has not started when ``cancel``)."""
        self._shutdown(cancel)
        if self.client is not None:
            self.client.close()
            self.client = None


def _client(address: str):
    try:
        from distributed import Client
    except ImportError:
        raise ConfigError("--scheduler needs Dask: pip install 'doc-aero[dask]'") from None
    try:
        if "://" in address:
            return Client(address, timeout="10s")
        if os.path.exists(address):
            return Client(scheduler_file=address, timeout="10s")
    except (OSError, TimeoutError) as exc:
        raise ConfigError(f"--scheduler: cannot reach {address}: {exc}") from None
    raise ConfigError(f"--scheduler: {address!r} is neither an address (tcp://host:8786) nor a "
                      "scheduler file")


def run_tasks(pool: Pool, fn: Callable, ctx: Any, tasks: list[list],
              on_done: Callable[[list, Any], None],
              on_failed: Callable[[list, BaseException], None],
              poll: Callable[[], None] | None = None) -> None:
    """Run ``fn(ctx, task)`` for every task, calling ``on_done(task, result)`` as each
    finishes (in the parent, one at a time) and ``on_failed([case], exc)`` for a case whose
    worker failed on every attempt. ``poll()`` is called a few times a second."""
    queue: deque[tuple[list, int]] = deque((t, 1) for t in tasks)
    running: dict[Future, tuple[list, int]] = {}
    limit = 2 * pool.slots
    try:
        while queue or running:
            while queue and len(running) < limit:
                task, attempt = queue.popleft()
                running[pool.executor.submit(fn, ctx, task)] = (task, attempt)
            done, _ = wait(list(running), timeout=0.25, return_when=FIRST_COMPLETED)
            if poll is not None:
                poll()
            broken = False
            for future in done:
                task, attempt = running.pop(future)
                try:
                    result = future.result()
                except BrokenProcessPool as exc:
                    broken = True
                    _retry(queue, task, attempt, exc, on_failed)
                    continue
                except Exception as exc:  # the worker died, or the cluster lost the task
                    _retry(queue, task, attempt, exc, on_failed)
                    continue
                on_done(task, result)
            if broken:
                for future, (task, attempt) in list(running.items()):
                    future.cancel()
                    _retry(queue, task, attempt, BrokenProcessPool("a worker died"),
                           on_failed)
                running.clear()
                pool.renew()
    finally:
        for future in running:
            future.cancel()


def _retry(queue, task, attempt, exc, on_failed) -> None:
    if attempt < MAX_ATTEMPTS:
        queue.append((task, attempt + 1))
    elif len(task) > 1:  # then each case alone, as many times
        queue.extend(([case], 1) for case in task)
    else:
        on_failed(task, exc)
