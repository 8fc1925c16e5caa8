"""The mutants of bench/mutation_audit_round3b.py classed as equivalent: each one's outputs on
a set of inputs, with and without the mutant planted, must be identical.

    python bench/mutation_audit_round3b_equivalent.py      # every equivalent mutant
    python bench/mutation_audit_round3b_equivalent.py 3    # one, by number

It plants each mutant alone (refusing to start when docopt_cli/ has uncommitted changes),
runs the probe in a fresh interpreter, reverts it with ``git checkout``, and prints whether
the outputs are identical.
"""
import importlib.util
import os
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

#: mutant number -> a probe printing what the mutant could change
PROBES = {
    # the climb's verdict: the flights blocked at the ground and mid-climb (the passes that
    # move the layers' state up to the blocked one), feasible and too-short flights
    3: """
import dataclasses
from tests.flight.test_whole import e430, efanx, taxi
from docopt_cli.flight import FlightPlan, solve_flight
for mk, powers, alts in ((e430, (16e3, 17e3, 18e3, 20e3, 25e3), (3000.0, 5000.0, 8000.0)),
                         (taxi, (130e3, 150e3, 200e3), (3000.0, 6000.0)),
                         (efanx, (2e6, 3e6), (8000.0,))):
    for pw in powers:
        for h in alts:
            p = mk(altitude=h)
            p = dataclasses.replace(p, aircraft=dataclasses.replace(p.aircraft, max_power=pw))
            s = solve_flight(p, FlightPlan(0.0, 0.0))
            print(mk.__name__, pw, h, s.status, s.message, s.doc_usd if s.success else None)
""",
}


def main():
    spec = importlib.util.spec_from_file_location(
        "audit", os.path.join(ROOT, "bench", "mutation_audit_round3b.py"))
    audit = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(audit)
    dirty = subprocess.run(["git", "status", "--porcelain", "--", "docopt_cli"], cwd=ROOT,
                           capture_output=True, text=True).stdout
    if dirty.strip():
        sys.exit("docopt_cli/ has uncommitted changes: commit or stash them first")
    only = {int(a) for a in sys.argv[1:]}
    for k, probe in PROBES.items():
        if only and k not in only:
            continue
        name, path, old, new, _ = audit.M[k - 1]

        def run():
            return subprocess.run([sys.executable, "-c", probe], cwd=ROOT, capture_output=True,
                                  text=True, check=True).stdout
        before = run()
        full = os.path.join(ROOT, path)
        text = open(full).read()
        assert text.count(old) == 1
        open(full, "w").write(text.replace(old, new))
        try:
            after = run()
        finally:
            subprocess.run(["git", "checkout", "--", path], cwd=ROOT)
        lines = before.count("\n")
        print(f"mutant {k} ({name}): {lines} lines of output, "
              f"{'identical' if before == after else 'DIFFERENT'}")


if __name__ == "__main__":
    main()
