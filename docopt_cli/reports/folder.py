"""The atomic folder writer: one run's reports written all or nothing (temporary files, an
exclusive lock on the folder, ``summary.json`` renamed last)."""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

#: The report files doc-aero writes. A run removes those of an earlier run that it does not
#: write itself (a plan's path.csv, figures without --plot), so that a folder never mixes runs;
#: other files in the folder are never touched.
REPORT_NAMES = ("summary.json", "profile.csv", "path.csv", "profile.png", "path.png",
                "convergence.png", "path.geojson", "map.html", "altitude.png", "ensemble.png")


class ReportError(Exception):
    """The reports could not be written."""


def new_run_id() -> str:
    """A short random identifier shared by every file of one run."""
    import uuid

    return uuid.uuid4().hex[:12]


class ReportWriter:
    """Writes one run's reports into a folder, all or nothing.

    :meth:`stage` writes every file to a temporary file in the folder (creating the folder if
    needed); :meth:`commit` then takes an exclusive lock on the folder, removes the reports of
    an earlier run that this run does not write, and renames each temporary file into place,
    with SIGINT and SIGTERM held back until it is done. Leaving the ``with`` block without a
    commit (an error, Ctrl-C, SIGTERM) removes the temporary files and any folder that
    :meth:`stage` created, so a failed run leaves the folder as it was.
    """

    def __init__(self, folder):
        self.folder = Path(folder)
        self._temps: list[tuple[Path, Path]] = []
        self._created: list[Path] = []
        self._committed = False

    def __enter__(self) -> ReportWriter:
        return self

    def __exit__(self, *exc) -> None:
        if not self._committed:
            self.abort()

    def _make_folder(self) -> None:
        missing = []
        p = self.folder
        while not p.exists() and p != p.parent:
            missing.append(p)
            p = p.parent
        try:
            self.folder.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise ReportError(f"cannot create output folder {self.folder}: "
                              f"{exc.strerror or exc}") from None
        self._created = missing  # deepest first
        if not self.folder.is_dir():
            raise ReportError(f"output path {self.folder} exists and is not a folder")

    def stage(self, files: dict[str, str | bytes]) -> None:
        """Write every file to a temporary file in the folder."""
        self._make_folder()
        mask = os.umask(0)
        os.umask(mask)
        try:
            for name, content in files.items():
                fd, tmp_name = tempfile.mkstemp(prefix=f".{name}.", suffix=".tmp",
                                                dir=self.folder)
                self._temps.append((Path(tmp_name), self.folder / name))
                with os.fdopen(fd, "wb") as fh:
                    fh.write(content if isinstance(content, bytes) else content.encode("utf-8"))
                os.chmod(tmp_name, 0o666 & ~mask)  # mkstemp makes 0600; reports are ordinary
        except OSError as exc:
            self.abort()
            raise ReportError(f"cannot write reports to {self.folder}: "
                              f"{exc.strerror or exc}") from None

    def commit(self) -> list[Path]:
        """Rename the staged files into place under the folder's lock; returns their paths."""
        import signal

        held = {signal.SIGINT, signal.SIGTERM}
        old_mask = signal.pthread_sigmask(signal.SIG_BLOCK, held)
        lock = None
        backups: list[tuple[Path, Path]] = []  # (hard link of an earlier report, its name)
        try:
            lock = _lock_folder(self.folder)
            # Keep the earlier run's reports as hard links, so that a failure part-way through
            # the renames can put the folder back as it was.
            for name in REPORT_NAMES:
                final = self.folder / name
                if final.exists():
                    backup = self.folder / f".{name}.{os.getpid()}.bak"
                    os.link(final, backup)
                    backups.append((backup, final))
            written = {final.name for _, final in self._temps}
            for name in REPORT_NAMES:  # reports of an earlier run that this one does not write
                if name not in written:
                    (self.folder / name).unlink(missing_ok=True)
            # summary.json last: once it is there, every file it describes is too.
            order = sorted(self._temps, key=lambda pair: pair[1].name == "summary.json")
            for tmp, final in order:
                os.replace(tmp, final)
            self._committed = True
        except OSError as exc:
            _restore(backups, [final for _, final in self._temps])
            backups = []
            raise ReportError(f"cannot write reports to {self.folder}: "
                              f"{exc.strerror or exc}") from None
        finally:
            for backup, _ in backups:
                backup.unlink(missing_ok=True)
            if lock is not None:
                os.close(lock)  # releases the lock
            if not self._committed:
                self.abort()
            signal.pthread_sigmask(signal.SIG_SETMASK, old_mask)
        return [final for _, final in self._temps]

    def abort(self) -> None:
        """Remove the temporary files, and the folders that :meth:`stage` created if empty."""
        for tmp, _ in self._temps:
            try:
                tmp.unlink(missing_ok=True)
            except OSError:
                pass
        self._temps = [] if not self._committed else self._temps
        for folder in self._created:
            try:
                folder.rmdir()
            except OSError:
                break
        self._created = []


def _restore(backups: list[tuple[Path, Path]], new_names: list[Path]) -> None:
    """Put the earlier run's reports back after a failed commit: remove what this run renamed
    into place, then move each hard-linked earlier report back to its name."""
    kept = {final for _, final in backups}
    for final in new_names:
        if final not in kept:
            try:
                final.unlink(missing_ok=True)
            except OSError:
                pass
    for backup, final in backups:
        try:
            if final.exists() and os.path.samefile(backup, final):
                backup.unlink()  # never replaced: rename() between two links does nothing
            else:
                os.replace(backup, final)
        except OSError:
            pass


def _lock_folder(folder: Path) -> int:
    """An exclusive lock on the folder itself (never a lock file in it), as an open fd."""
    fd = os.open(folder, os.O_RDONLY)
    try:
        import fcntl

        fcntl.flock(fd, fcntl.LOCK_EX)
    except ImportError:  # no flock on this platform: renames are still atomic one by one
        pass
    except OSError:
        os.close(fd)
        raise
    return fd


def write_reports(folder, files: dict[str, str | bytes]) -> list[Path]:
    """Write text (or PNG bytes) into ``folder`` as one run's reports, all or nothing (see
    :class:`ReportWriter`).

    Raises
    ------
    ReportError
        When the folder cannot be created or written.
    """
    with ReportWriter(folder) as writer:
        writer.stage(files)
        return writer.commit()
