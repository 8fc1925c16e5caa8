"""Running tasks through a :mod:`concurrent.futures` executor: a local process pool, or a Dask
cluster through ``Client.get_executor()``; the same code drives both.

A task that raises (its worker died, the cluster lost it) is submitted again, up to
:data:`MAX_ATTEMPTS` times; then its cases are tried one by one, as many times each, so that a
case that kills its worker fails alone, as a row of class ``error``.

Local workers die with the process that started them (Linux's parent-death signal, else a
watchdog thread), and a pool that is replaced, interrupted or closed has its processes
stopped within seconds (a worker killed while it held the pool's queue may otherwise leave
the others blocked for ever). Every wait on a Dask scheduler has a deadline.
"""

from __future__ import annotations

import json
import os
import signal
import socket
import stat
import threading
import time
from collections import deque
from collections.abc import Callable
from concurrent.futures import FIRST_COMPLETED, Executor, Future, wait
from concurrent.futures.process import BrokenProcessPool
from typing import Any

from ..config.errors import ConfigError

#: Times a task is submitted before its cases are run one by one.
MAX_ATTEMPTS = 3
#: Local workers per core at most: the cases are CPU-bound, so more only add memory (each
#: worker imports numpy, scipy and numba and holds the base config) and contention.
WORKERS_PER_CORE = 4
#: Seconds a Dask scheduler has to answer (the TCP connection, its handshake, the client).
SCHEDULER_TIMEOUT = 10.0
#: Largest scheduler file read [bytes] (Dask's are a few hundred).
MAX_SCHEDULER_FILE = 1_000_000
#: Seconds idle workers have to exit when the pool closes normally, before they are killed.
CLOSE_GRACE = 5.0
_PROTOCOLS = ("tcp", "tls", "ws", "wss", "ucx", "inproc")


def _init_worker(parent: int) -> None:
    """Worker processes leave Ctrl-C to the parent, which stops them, and die with it."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    _die_with_parent(parent)


def _die_with_parent(parent: int) -> None:
    """Linux: the kernel sends SIGKILL when the parent dies (``prctl(PR_SET_PDEATHSIG)``);
    elsewhere a daemon thread checks every second that the parent is still there."""
    armed = False
    try:
        import ctypes

        libc = ctypes.CDLL(None, use_errno=True)
        armed = libc.prctl(1, signal.SIGKILL, 0, 0, 0) == 0  # PR_SET_PDEATHSIG
    except (OSError, AttributeError):
        pass
    if os.getppid() != parent:  # the parent died before the signal was armed
        os._exit(1)
    if not armed:
        def watch():
            while os.getppid() == parent:
                time.sleep(1.0)
            os._exit(1)

        threading.Thread(target=watch, daemon=True).start()


def default_workers() -> int:
    """One worker per core this process may use."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # not on Linux
        return max(1, os.cpu_count() or 1)


def max_workers() -> int:
    """The most local workers a sweep starts: :data:`WORKERS_PER_CORE` per core."""
    return WORKERS_PER_CORE * default_workers()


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
            check_workers(workers)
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
                                   initializer=_init_worker, initargs=(os.getpid(),))

    def renew(self) -> None:
        """Replace a broken local pool (its surviving processes are killed)."""
        self._shutdown(cancel=True)
        self.executor = self._new()

    def _shutdown(self, cancel: bool) -> None:
        if self.client is not None:  # Dask's executor: cancels what has not finished
            self.executor.shutdown(wait=not cancel)
            return
        # The processes, taken before shutdown forgets them: idle ones exit on the
        # shutdown's sentinel; any left after the grace (a worker blocked on a queue that a
        # killed one held, or a task still running when cancelled) are killed.
        processes = list((getattr(self.executor, "_processes", None) or {}).values())
        self.executor.shutdown(wait=False, cancel_futures=True)
        deadline = time.monotonic() + (0.0 if cancel else CLOSE_GRACE)
        for process in processes:
            process.join(max(0.0, deadline - time.monotonic()))
        for process in processes:
            if process.is_alive():
                process.kill()
        for process in processes:
            process.join(1.0)

    def close(self, cancel: bool = False) -> None:
        """Stop the executor (cancelling what has not started when ``cancel``)."""
        self._shutdown(cancel)
        if self.client is not None:
            self.client.close()
            self.client = None


def check_workers(workers) -> None:
    """``workers`` is None, 0 (in this process) or a count up to :func:`max_workers`.

    Raises
    ------
    ConfigError
        Naming ``--workers`` and the limit.
    """
    if workers is None:
        return
    if isinstance(workers, bool) or not isinstance(workers, int) or workers < 0:
        raise ConfigError(f"--workers: {workers!r} is not a number of processes (0 or more)")
    if workers > max_workers():
        raise ConfigError(f"--workers: {workers} is more than the {max_workers()} this machine "
                          f"runs usefully ({WORKERS_PER_CORE} per core: the cases are "
                          "CPU-bound, more processes only add memory); use a Dask cluster "
                          "(--scheduler) for more")


def scheduler_address(value: str) -> str:
    """The Dask address that ``--scheduler`` names: an address (checked for form), or the
    ``address`` of a scheduler file (a regular JSON file of at most
    :data:`MAX_SCHEDULER_FILE` bytes).

    Raises
    ------
    ConfigError
        One line naming the value and what is wrong with it.
    """
    if not isinstance(value, str) or not value.strip():
        raise ConfigError("--scheduler: empty (an address such as tcp://host:8786, or a "
                          "scheduler file)")
    if "://" in value:
        return _checked_address(value, "--scheduler")
    try:
        info = os.stat(value)
    except FileNotFoundError:
        raise ConfigError(f"--scheduler: {value!r} is neither an address (tcp://host:8786) "
                          "nor a scheduler file") from None
    except (OSError, ValueError) as exc:
        raise ConfigError(f"--scheduler: cannot read {value!r}: {exc}") from None
    if not stat.S_ISREG(info.st_mode):
        raise ConfigError(f"--scheduler: {value} is not a regular file (a scheduler file is "
                          "the JSON that dask scheduler --scheduler-file writes)")
    if info.st_size > MAX_SCHEDULER_FILE:
        raise ConfigError(f"--scheduler: {value} has {info.st_size:,} bytes, more than a "
                          f"scheduler file's {MAX_SCHEDULER_FILE:,}")
    try:
        with open(value, "rb") as fh:
            data = json.loads(fh.read(MAX_SCHEDULER_FILE + 1))
    except OSError as exc:
        raise ConfigError(f"--scheduler: cannot read {value}: {exc.strerror}") from None
    except (ValueError, RecursionError):
        raise ConfigError(f"--scheduler: {value} is not a scheduler file (not JSON)") from None
    address = data.get("address") if isinstance(data, dict) else None
    if not isinstance(address, str):
        raise ConfigError(f"--scheduler: {value} is not a scheduler file (it has no address)")
    return _checked_address(address, f"--scheduler: {value}")


def _checked_address(address: str, where: str) -> str:
    scheme, _, rest = address.partition("://")
    if len(address) > 1000 or any(c.isspace() or not c.isprintable() for c in address):
        raise ConfigError(f"{where}: {address[:60]!r} is not an address")
    if scheme not in _PROTOCOLS:
        raise ConfigError(f"{where}: {address!r}: unknown protocol {scheme!r} (one of "
                          f"{', '.join(_PROTOCOLS)}; e.g. tcp://host:8786)")
    if scheme in ("inproc", "ucx"):
        if not rest:
            raise ConfigError(f"{where}: {address!r} names no host")
        return address
    try:
        _host_port(rest)
    except ValueError as exc:
        raise ConfigError(f"{where}: {address!r}: {exc}") from None
    return address


def _host_port(rest: str) -> tuple[str, int]:
    """``(host, port)`` of an address after its ``scheme://`` (the port 8786 if none)."""
    if rest.startswith("["):  # an IPv6 literal
        host, _, tail = rest[1:].partition("]")
        if tail and not tail.startswith(":"):
            raise ValueError("not host:port")
        port = tail[1:] if tail else None
    else:
        host, colon, port_text = rest.partition(":")
        port = port_text if colon else None
    if not host or any(c in host for c in "/:[]@?#"):
        raise ValueError("names no host (tcp://host:8786)")
    if port is None:
        return host, 8786
    if not (port.isdigit() and 1 <= int(port) <= 65535):
        raise ValueError(f"the port {port!r} is not a number from 1 to 65535")
    return host, int(port)


def _answers(address: str, timeout: float) -> None:
    """A TCP scheduler accepts a connection and sends its handshake within ``timeout``
    (Dask's own connect waits for ever on a listener that accepts and says nothing)."""
    scheme, _, rest = address.partition("://")
    if scheme != "tcp":
        return
    try:
        with socket.create_connection(_host_port(rest), timeout=timeout) as sock:
            sock.settimeout(timeout)
            if not sock.recv(1):
                raise ConfigError(f"--scheduler: {address} closed the connection without "
                                  "answering (not a Dask scheduler?)")
    except TimeoutError:
        raise ConfigError(f"--scheduler: {address} did not answer within {timeout:g} s (not "
                          "a Dask scheduler, or a busy one)") from None
    except OSError as exc:
        raise ConfigError(f"--scheduler: cannot reach {address}: "
                          f"{exc.strerror or exc}") from None


def _client(value: str):
    address = scheduler_address(value)
    try:
        from distributed import Client
    except ImportError:
        raise ConfigError("--scheduler needs Dask: pip install 'doc-aero[dask]'") from None
    _answers(address, SCHEDULER_TIMEOUT)
    # The client in a thread with a deadline: a listener that answers garbage may hold Dask's
    # connect past its own timeout.
    out: dict[str, Any] = {}

    def connect():
        try:
            out["client"] = Client(address, timeout=f"{SCHEDULER_TIMEOUT:g}s")
        except BaseException as exc:  # reported in the caller's thread
            out["error"] = exc

    thread = threading.Thread(target=connect, name="doc-aero-dask-connect", daemon=True)
    thread.start()
    thread.join(2 * SCHEDULER_TIMEOUT)
    if thread.is_alive():
        raise ConfigError(f"--scheduler: {address} did not complete Dask's handshake within "
                          f"{2 * SCHEDULER_TIMEOUT:g} s (not a Dask scheduler?)")
    if "error" in out:
        exc = out["error"]
        raise ConfigError(f"--scheduler: cannot use {address} as a Dask scheduler "
                          f"({type(exc).__name__}: {str(exc)[:200]})")
    return out["client"]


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
