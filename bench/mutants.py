"""The runner the hand-planted mutation audits share (bench/mutation_audit*.py): each mutant a
one-line textual change ``(name, file, old, new, tests)``, planted alone, the covering test
files run with ``pytest -x`` (600 s at most), the file restored with ``git checkout`` before
the next; one JSON row a mutant appended to a results file (caught or not, the first failing
tests, the time). It refuses to start when docopt_cli/ has uncommitted changes (they would be
reverted)."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
PY = sys.executable


def run_audit(mutants, results: str, *, new_tests=None, args=None) -> None:
    """Plant and test ``mutants`` (numbers from 1) into ``ROOT/results``.

    ``args`` (default ``sys.argv[1:]``): mutant numbers to run (all without any), and, when
    ``new_tests`` is given, ``--new`` to run each mutant against ``new_tests(file)`` (the
    audit's own test files) instead of its covering tests."""
    args = sys.argv[1:] if args is None else args
    new_only = "--new" in args and new_tests is not None
    only = {a for a in args if a != "--new"}
    out = os.path.join(ROOT, results)
    dirty = subprocess.run(["git", "status", "--porcelain", "--", "docopt_cli"], cwd=ROOT,
                           capture_output=True, text=True).stdout
    if dirty.strip():
        sys.exit("docopt_cli/ has uncommitted changes: commit or stash them first")
    for k, (name, path, old, new, tests) in enumerate(mutants, 1):
        if only and str(k) not in only:
            continue
        if new_only:
            tests = new_tests(path)
        full = os.path.join(ROOT, path)
        text = open(full).read()
        if text.count(old) != 1:
            rec = dict(k=k, name=name, error=f"matches {text.count(old)}")
            open(out, "a").write(json.dumps(rec) + "\n")
            continue
        line = text[:text.index(old)].count("\n") + 1 + \
            next(i for i, (a, b) in enumerate(zip(old.split("\n"), new.split("\n"))) if a != b)
        open(full, "w").write(text.replace(old, new))
        t0 = time.time()
        try:
            # -rfE: the failing test's name in the summary (the project's addopts set -rs)
            p = subprocess.run(f"timeout 600 {PY} -m pytest -x -q -rfE -p no:cacheprovider "
                               f"-p no:randomly {tests}", shell=True, cwd=ROOT,
                               capture_output=True, text=True)
            rc = p.returncode
            failed = [row for row in p.stdout.splitlines() if row.startswith(("FAILED", "ERROR"))]
        finally:
            subprocess.run(["git", "checkout", "--", path], cwd=ROOT)
        rec = dict(k=k, name=name, file=f"{path}:{line}", rc=rc, caught=rc not in (0, 124),
                   hang=rc == 124, by=failed[:2], secs=round(time.time() - t0, 1),
                   new_only=new_only,
                   tail=p.stdout.splitlines()[-1:] if p.stdout else p.stderr[-300:])
        open(out, "a").write(json.dumps(rec) + "\n")
