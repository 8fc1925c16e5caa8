"""The checkpoint of a sweep: one JSON line per finished case, appended as tasks finish.

The first line says which sweep the file belongs to (the hash of its inputs, files included).
Each row is stored with a hash of itself and of those inputs, ``{"h": ..., "r": row}``, so
that a resume takes only rows this sweep wrote and nobody edited. Each task's rows are
appended with one ``write`` of whole lines and flushed to disk, so that a crash leaves at worst
a torn last line. :meth:`Checkpoint.resume` keeps the rows that check out (a known case, a
known exit class, an intact hash) and rewrites the file with them: the others are run again.
"""

from __future__ import annotations

import hashlib
import json
import os
import tempfile
from pathlib import Path
from typing import Any

from ..config.errors import ConfigError

#: File name of the checkpoint in the sweep's folder.
CHECKPOINT_NAME = ".sweep-checkpoint.jsonl"
#: Format version written in the first line (2: rows with their hash).
FORMAT = 2
#: Exit classes a row may have.
EXIT_CLASSES = ("ok", "infeasible", "invalid", "error")


def _row_hash(key: str, text: str) -> str:
    return hashlib.sha256((key + "\n" + text).encode()).hexdigest()[:32]


def encode_rows(rows: list[dict[str, Any]], key: str = "") -> bytes:
    """Rows as checkpoint lines (JSON, one row a line, with its hash under ``key``: the
    sweep's inputs hash)."""
    out = []
    for row in rows:
        text = json.dumps(row)
        out.append(f'{{"h": "{_row_hash(key, text)}", "r": {text}}}\n')
    return "".join(out).encode()


def decode_rows(text: bytes) -> list[dict[str, Any]]:
    """The rows of :func:`encode_rows` (unchecked: lines this process just wrote)."""
    return [json.loads(line)["r"] for line in text.splitlines() if line]


def check_row(line: bytes, key: str, cases: int) -> dict[str, Any] | None:
    """The row of one checkpoint line, or None when it does not check out: not a row, its
    hash does not match (edited, or written for other inputs), a case number outside the
    sweep's ``cases``, or an unknown exit class."""
    try:
        item = json.loads(line)
        row = item["r"]
        text = json.dumps(row)
        if not isinstance(row, dict) or item["h"] != _row_hash(key, text):
            return None
        index = row["case"]
    except (ValueError, KeyError, TypeError, RecursionError):
        return None
    if not isinstance(index, int) or isinstance(index, bool) or not 0 <= index < cases:
        return None
    if row.get("exit_class") not in EXIT_CLASSES:
        return None
    return row


class Checkpoint:
    """An open checkpoint, appended to by :meth:`append`."""

    def __init__(self, path: Path, fd: int):
        self.path = path
        self._fd = fd

    @classmethod
    def start(cls, folder: Path, inputs_hash: str, cases: int) -> Checkpoint:
        """A new, empty checkpoint (replacing any earlier one, atomically)."""
        folder.mkdir(parents=True, exist_ok=True)
        header = {"doc_aero_sweep_checkpoint": FORMAT, "inputs_hash": inputs_hash,
                  "cases": cases}
        _write_atomic(folder, (json.dumps(header) + "\n").encode())
        path = folder / CHECKPOINT_NAME
        return cls(path, os.open(path, os.O_WRONLY | os.O_APPEND))

    @classmethod
    def resume(cls, folder: Path, inputs_hash: str, cases: int
               ) -> tuple[Checkpoint, dict[int, dict], int]:
        """The checkpoint of an interrupted run of the same sweep, its rows by case, and how
        many lines were dropped (rows that do not check out, see :func:`check_row`; their
        cases run again). The file is rewritten with the rows kept.

        Raises
        ------
        ConfigError
            When there is no checkpoint, or it belongs to other inputs.
        """
        path = folder / CHECKPOINT_NAME
        try:
            data = path.read_bytes()
        except FileNotFoundError:
            raise ConfigError(f"--resume: no checkpoint in {folder} (nothing to resume; run "
                              "without --resume)") from None
        except OSError as exc:
            raise ConfigError(f"--resume: cannot read {path}: {exc.strerror}") from None
        lines = data.split(b"\n")
        try:
            header = json.loads(lines[0])
            ok = isinstance(header, dict) and header.get("doc_aero_sweep_checkpoint") == FORMAT
        except (ValueError, RecursionError):
            ok = False
        if not ok:
            raise ConfigError(f"--resume: {path} is not a checkpoint of this doc-aero's sweeps "
                              "(another file, or an older version's); run without --resume")
        if header.get("inputs_hash") != inputs_hash:
            raise ConfigError(f"--resume: the sweep's inputs (the sweep file, its base config "
                              f"or the files they name) changed since the checkpoint in "
                              f"{folder}; run without --resume to start over")
        rows: dict[int, dict] = {}
        kept: list[bytes] = []
        dropped = 0
        for line in lines[1:-1]:  # the last piece has no newline: empty, or a torn line
            row = check_row(line, inputs_hash, cases)
            if row is None:
                dropped += 1
                continue
            if row["case"] not in rows:
                kept.append(line + b"\n")
            rows[row["case"]] = row
        if lines[-1]:
            dropped += 1
        if dropped:
            _write_atomic(folder, lines[0] + b"\n" + b"".join(kept))
        return cls(path, os.open(path, os.O_WRONLY | os.O_APPEND)), rows, dropped

    def append(self, rows: list[dict[str, Any]]) -> None:
        """Append finished rows: one write of whole lines, then to disk."""
        if rows:
            self.append_lines(encode_rows(rows))

    def append_lines(self, text: bytes) -> None:
        """Append rows already encoded by :func:`encode_rows`."""
        if not text:
            return
        view = memoryview(text)
        while view:
            written = os.write(self._fd, view)
            view = view[written:]
        os.fsync(self._fd)

    def rows_on_disk(self) -> int:
        """Whole row lines in the file now (the count an interrupted sweep reports: what a
        resume will find, even when the interrupt fell between a write and its bookkeeping)."""
        lines = 0
        try:
            with open(self.path, "rb") as fh:
                for block in iter(lambda: fh.read(1 << 20), b""):
                    lines += block.count(b"\n")
        except OSError:
            return 0
        return max(lines - 1, 0)  # the header

    def close(self) -> None:
        """Close the file (it stays on disk)."""
        if self._fd >= 0:
            os.close(self._fd)
            self._fd = -1


def _write_atomic(folder: Path, data: bytes) -> None:
    """The checkpoint's content replaced by ``data`` (written aside, then renamed)."""
    fd, tmp = tempfile.mkstemp(prefix=".sweep-checkpoint.", suffix=".tmp", dir=folder)
    try:
        with os.fdopen(fd, "wb") as fh:
            fh.write(data)
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, folder / CHECKPOINT_NAME)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


#: File name of the lock a running sweep holds in its folder.
LOCK_NAME = ".sweep.lock"


class FolderLock:
    """One sweep at a time in a folder: an exclusive, non-blocking ``flock`` on
    :data:`LOCK_NAME`, held while the sweep runs (the kernel drops it when the process ends,
    however it ends). The file names the holder, for the message of a second sweep."""

    def __init__(self, folder: Path, sweep_file: str):
        self.folder, self._fd = folder, -1
        folder.mkdir(parents=True, exist_ok=True)
        path = folder / LOCK_NAME
        try:
            import fcntl
        except ImportError:  # no flock on this platform: nothing to hold
            return
        fd = os.open(path, os.O_RDWR | os.O_CREAT, 0o644)
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            try:
                holder = json.loads(os.pread(fd, 4096, 0) or b"{}")
            except (ValueError, OSError, RecursionError):
                holder = {}
            os.close(fd)
            who = (f"pid {holder.get('pid')}, sweep {holder.get('sweep')}"
                   if isinstance(holder, dict) and holder.get("pid") else "another process")
            raise ConfigError(f"{folder}: another sweep is running in this folder ({who}); "
                              "wait for it, or give --out another folder") from None
        os.ftruncate(fd, 0)
        os.pwrite(fd, json.dumps({"pid": os.getpid(), "sweep": sweep_file}).encode(), 0)
        self._fd = fd

    def release(self) -> None:
        """Let the next sweep in."""
        if self._fd >= 0:
            os.close(self._fd)
            self._fd = -1
