"""Atomic reports: ``write_reports`` writes every file to a temporary file, then renames them.

A spy replaces ``open``/``io.open``/``os.fdopen`` (every way the module, or a rewrite of it,
could open a file for writing) and ``os.replace``/``os.rename``. At every write and every
rename it records what the final report names hold, so that a report ever seen half-written,
or a temporary file left behind, fails the test whatever the implementation.
"""

from __future__ import annotations

import builtins
import errno
import io
import os
from pathlib import Path

import pytest

from docopt_cli.reports.folder import ReportError, write_reports

_REAL_OPEN = io.open

OLD = {"profile.csv": "distance_m\n0\n1\n", "summary.json": '{"doc_usd": 1.0}\n'}
NEW = {"profile.csv": "distance_m,time_s\n" + "".join(f"{i},{2 * i}\n" for i in range(500)),
       "summary.json": '{\n  "doc_usd": 2509.27\n}\n',
       "profile.png": b"\x89PNG\r\n\x1a\n" + bytes(range(256)) * 20}


def _read(path: Path):
    if not path.exists():
        return None
    with _REAL_OPEN(path, "rb") as fh:
        data = fh.read()
    return data


def _as_bytes(content):
    return content if isinstance(content, bytes) else content.encode("utf-8")


class _Writer:
    """A file opened for writing; the failing one writes half its data, then the disk is full."""

    def __init__(self, fh, spy, fail):
        self._fh, self._spy, self._fail = fh, spy, fail

    def write(self, data):
        self._spy.check("before a write")
        if self._fail:
            self._fh.write(data[: len(data) // 2])
            self._fh.flush()
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))
        n = self._fh.write(data)
        self._spy.check("after a write")
        return n

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        return self._fh.__exit__(*exc)

    def __getattr__(self, name):
        return getattr(self._fh, name)


class Spy:
    """Watch a folder while ``write_reports`` writes ``NEW`` into it.

    ``fail_write``: the n-th file opened for writing fails halfway (ENOSPC). ``fail_rename``:
    the n-th rename fails (EIO) without renaming.
    """

    def __init__(self, monkeypatch, folder, *, fail_write=None, fail_rename=None):
        self.folder = folder
        self.old = {name: _read(folder / name) for name in NEW}
        self.allowed = {name: {self.old[name], _as_bytes(NEW[name])} for name in NEW}
        self.violations = []
        self.opened = self.renamed = 0
        self.fail_write, self.fail_rename = fail_write, fail_rename
        real_fdopen, real_replace, real_rename = os.fdopen, os.replace, os.rename

        def wrap(fh, mode):
            if not any(c in mode for c in "wax+"):
                return fh
            self.opened += 1
            return _Writer(fh, self, self.opened == self.fail_write)

        inside_fdopen = []

        def fake_open(file, mode="r", *args, **kwargs):
            fh = _REAL_OPEN(file, mode, *args, **kwargs)
            return fh if inside_fdopen else wrap(fh, mode)

        def fake_fdopen(fd, mode="r", *args, **kwargs):
            inside_fdopen.append(fd)  # os.fdopen calls io.open: count the file once
            try:
                fh = real_fdopen(fd, mode, *args, **kwargs)
            finally:
                inside_fdopen.pop()
            return wrap(fh, mode)

        def renaming(real):
            def rename(src, dst, *args, **kwargs):
                self.check("before a rename")
                self.renamed += 1
                if self.renamed == self.fail_rename:
                    raise OSError(errno.EIO, os.strerror(errno.EIO))
                real(src, dst, *args, **kwargs)
                self.check("after a rename")
            return rename

        monkeypatch.setattr(builtins, "open", fake_open)
        monkeypatch.setattr(io, "open", fake_open)
        monkeypatch.setattr(os, "fdopen", fake_fdopen)
        monkeypatch.setattr(os, "replace", renaming(real_replace))
        monkeypatch.setattr(os, "rename", renaming(real_rename))

    def check(self, when):
        for name in NEW:
            content = _read(self.folder / name)
            if content not in self.allowed[name]:
                state = "missing" if content is None else f"{len(content)} bytes"
                self.violations.append(f"{when}: {name} is {state}, neither the old report "
                                       "nor the new one")


def _earlier_run(folder):
    folder.mkdir()
    for name, text in OLD.items():
        (folder / name).write_text(text)


def test_successful_write_never_exposes_a_partial_file(tmp_path, monkeypatch):
    folder = tmp_path / "out"
    _earlier_run(folder)
    mask = os.umask(0o022)
    try:
        with monkeypatch.context() as m:
            spy = Spy(m, folder)
            written = write_reports(folder, NEW)
            spy.check("at the end")
    finally:
        os.umask(mask)
    assert not spy.violations, spy.violations
    assert spy.opened >= len(NEW) and spy.renamed >= len(NEW)  # the spy saw the writes
    assert written == [folder / name for name in NEW]
    assert sorted(os.listdir(folder)) == sorted(NEW)  # no temporary file left
    for name, content in NEW.items():
        assert (folder / name).read_bytes() == _as_bytes(content)
        # Ordinary files (rw-r--r-- under umask 022), not mkstemp's private 0600.
        assert (folder / name).stat().st_mode & 0o777 == 0o644


@pytest.mark.parametrize("fail_write, fail_rename", [
    (1, None), (2, None), (3, None), (None, 1), (None, 2), (None, 3),
], ids=["write1", "write2", "write3", "rename1", "rename2", "rename3"])
def test_failed_write_leaves_no_partial_or_temporary_file(tmp_path, monkeypatch, fail_write,
                                                          fail_rename):
    folder = tmp_path / "out"
    _earlier_run(folder)  # profile.csv and summary.json from an earlier run, no profile.png
    with monkeypatch.context() as m:
        spy = Spy(m, folder, fail_write=fail_write, fail_rename=fail_rename)
        with pytest.raises(ReportError, match=r"cannot write reports to .*out: "):
            write_reports(folder, NEW)
        spy.check("at the end")
    assert not spy.violations, spy.violations
    left = sorted(os.listdir(folder))
    assert set(left) <= set(NEW), f"temporary files left behind: {left}"
    if fail_write is not None:
        # Nothing is renamed before every file is written: the earlier run stays whole.
        assert left == sorted(OLD)
        for name, text in OLD.items():
            assert (folder / name).read_text() == text
    for name in left:
        assert _read(folder / name) in spy.allowed[name]


def test_failed_write_in_a_new_folder_removes_the_folders_it_made(tmp_path, monkeypatch):
    folder = tmp_path / "new" / "out"
    with monkeypatch.context() as m:
        Spy(m, folder, fail_write=2)
        with pytest.raises(ReportError, match="No space left on device"):
            write_reports(folder, NEW)
    # The run made new/ and new/out/; a failed run leaves the tree as it was.
    assert not folder.exists() and not folder.parent.exists() and tmp_path.is_dir()


def test_solve_whose_reports_cannot_be_written_keeps_the_earlier_run(tmp_path, monkeypatch):
    from typer.testing import CliRunner

    from docopt_cli.cli import app
    from tests.problems import CONFIGS

    folder = tmp_path / "out"
    _earlier_run(folder)
    real_replace, calls = os.replace, []

    def replace(src, dst, *args, **kwargs):
        calls.append(dst)
        if len(calls) == 2:
            raise OSError(errno.EIO, os.strerror(errno.EIO))
        real_replace(src, dst, *args, **kwargs)

    monkeypatch.setattr(os, "replace", replace)
    result = CliRunner().invoke(app, ["solve", str(CONFIGS / "e430.yaml"), "--out", str(folder)])
    assert result.exit_code == 2, result.output
    assert result.stderr.startswith("doc-aero: error: cannot write reports to ")
    assert "Input/output error" in result.stderr and "wrote" not in result.stdout
    assert sorted(os.listdir(folder)) == sorted(OLD)
    # One report was renamed into place before the failure; the commit put the earlier run
    # back, so the folder holds the earlier run, whole.
    assert {n: (folder / n).read_text() for n in OLD} == OLD


def test_failed_rename_leaves_the_earlier_run_whole(tmp_path, monkeypatch):
    folder = tmp_path / "out"
    _earlier_run(folder)
    with monkeypatch.context() as m:
        Spy(m, folder, fail_rename=2)
        with pytest.raises(ReportError):
            write_reports(folder, NEW)
    assert {name: (folder / name).read_text() for name in os.listdir(folder)} == OLD
