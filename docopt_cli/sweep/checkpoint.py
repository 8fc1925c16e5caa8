"""The checkpoint of a sweep: one JSON line per finished case, appended as tasks finish.

The first line says which sweep the file belongs to (the hash of its inputs). Each task's rows
are appended with one ``write`` of whole lines and flushed to disk, so that a crash leaves at
worst a torn last line, which :meth:`Checkpoint.resume` drops: the rows before it are intact.
"""

from __future__ import annotations

import json
import os
import tempfile
from pathlib import Path
from typing import Any

from ..config.errors import ConfigError

#: File name of the checkpoint in the sweep's folder.
CHECKPOINT_NAME = ".sweep-checkpoint.jsonl"
#: Format version written in the first line.
FORMAT = 1


def encode_rows(rows: list[dict[str, Any]]) -> bytes:
    """Rows as checkpoint lines (JSON, one row a line)."""
    return "".join(json.dumps(row) + "\n" for row in rows).encode()


def decode_rows(text: bytes) -> list[dict[str, Any]]:
    """The rows of :func:`encode_rows`."""
    return [json.loads(line) for line in text.splitlines() if line]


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
        fd, tmp = tempfile.mkstemp(prefix=".sweep-checkpoint.", suffix=".tmp", dir=folder)
        try:
            with os.fdopen(fd, "w") as fh:
                fh.write(json.dumps(header) + "\n")
                fh.flush()
                os.fsync(fh.fileno())
            os.replace(tmp, folder / CHECKPOINT_NAME)
        except BaseException:
            Path(tmp).unlink(missing_ok=True)
            raise
        path = folder / CHECKPOINT_NAME
        return cls(path, os.open(path, os.O_WRONLY | os.O_APPEND))

    @classmethod
    def resume(cls, folder: Path, inputs_hash: str) -> tuple[Checkpoint, dict[int, dict]]:
        """The checkpoint of an interrupted run of the same sweep, and its rows by case.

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
            ok = header.get("doc_aero_sweep_checkpoint") == FORMAT
        except (ValueError, AttributeError):
            ok = False
        if not ok:
            raise ConfigError(f"--resume: {path} is not a doc-aero sweep checkpoint")
        if header.get("inputs_hash") != inputs_hash:
            raise ConfigError(f"--resume: the sweep's inputs (the sweep file, its base config "
                              f"or their files) changed since the checkpoint in {folder}; "
                              "run without --resume to start over")
        rows: dict[int, dict] = {}
        good = len(lines[0]) + 1
        for line in lines[1:-1]:  # the last piece has no newline: empty, or a torn line
            try:
                row = json.loads(line)
                index = int(row["case"])
            except (ValueError, KeyError, TypeError):
                break
            rows[index] = row
            good += len(line) + 1
        if good < len(data):
            with open(path, "r+b") as fh:
                fh.truncate(good)
        return cls(path, os.open(path, os.O_WRONLY | os.O_APPEND)), rows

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

    def close(self) -> None:
        """Close the file (it stays on disk)."""
        if self._fd >= 0:
            os.close(self._fd)
            self._fd = -1
