"""Golden regression values of the paper's scenarios, each beside the paper's own (looser) figure.

The golden numbers are doc-aero's own results, kept to catch any change in them: they are not
an independent reference. The independent checks are the paper's figures next to them (its
Section V, within their printed precision) and the direct transcriptions in test_solve.py.
When a deliberate change moves a golden value, recompute it, say why in the commit, and update
the commit named here.
"""

from __future__ import annotations

import pytest

from docopt_cli.cruise import solve_cruise
from tests.problems import e430_kerosene_problem, e430_problem, efanx_problem

#: The commit at which the golden values below were computed (solve_cruise with its defaults).
GOLDEN_COMMIT = "03e5572"
#: Golden values agree to this relative tolerance (the solver's own tolerance is 1e-12).
GOLDEN_RTOL = 1e-9


def test_efanx_at_the_printed_density():
    s = solve_cruise(efanx_problem(0.4135))
    assert s.success, s.message
    # golden: doc-aero's own result at commit 03e5572, not an independent reference.
    assert s.doc_usd == pytest.approx(2509.2714387845604, rel=GOLDEN_RTOL)
    # The paper prints no DOC at its printed density 0.4135 kg/m^3 (its results need
    # 0.3653 kg/m^3); docs/paper-notes.md section 4: about 1,740 s and 1,142 kg there.
    assert s.flight_time == pytest.approx(1740, rel=2e-3)
    assert s.fuel_mass == pytest.approx(1142, rel=2e-3)


def test_efanx_at_the_density_of_the_papers_results():
    s = solve_cruise(efanx_problem(0.3653))
    assert s.success, s.message
    # golden: doc-aero's own result at commit 03e5572, not an independent reference
    # (2,363.10 USD as printed by `doc-aero solve configs/efanx-paper-results.yaml`).
    assert s.doc_usd == pytest.approx(2363.096519801198, rel=GOLDEN_RTOL)
    # Paper Section V-A: 2,362.16 USD (reproduced to 0.1 %, docs/paper-notes.md section 4).
    assert s.doc_usd == pytest.approx(2362.16, rel=1e-3)


def test_e430_urban():
    s = solve_cruise(e430_problem())
    assert s.success, s.message
    # golden: doc-aero's own result at commit 03e5572, not an independent reference.
    assert s.doc_usd == pytest.approx(0.23358296196219375, rel=GOLDEN_RTOL)
    # Paper Section V-B: 0.23 USD (printed to two decimals).
    assert s.doc_usd == pytest.approx(0.23, abs=0.005)


def test_e430_on_kerosene():
    s = solve_cruise(e430_kerosene_problem())
    assert s.success, s.message
    # golden: doc-aero's own result at commit 03e5572, not an independent reference.
    assert s.doc_usd == pytest.approx(1.4692458942710285, rel=GOLDEN_RTOL)
    # Paper Section V-B: "the DOC of the flight would rise to 1.48 USD" (S_fc = 1.1e-5 kg/(N s),
    # the same path); the paper does not say at which airspeed, so agreement to 1 %.
    assert s.doc_usd == pytest.approx(1.48, rel=1e-2)
