# ruff: noqa: E501  (the mutants are one line each, as they are planted)
"""The third round's fourth mutation audit (docs/mutation-audit.md, "Round three, fourth
audit"): new mutants, independent of bench/mutation_audit_round3.py's, round3b.py's and
round3c.py's (no line any of them mutates), of the time-dependent wind (model.py's
TimedWind, its reading by the integrators in cruise/integrate.py and cruise/general.py, the
whole flight's times in flight/whole.py and weather/flight.py), the hover integrated in time
and the profile's rows at their own charge (flight/vertical.py, flight/whole.py), the
battery's circuit (battery.py), the whole flight's config checks (config/flight.py), the
whole flight's verdicts (flight/whole.py, weather/run.py, weather/flight.py) and the sweep's
cases (sweep/cases.py).

The mechanism is the earlier audits' (bench/mutants.py): each mutant is a one-line change
of the package, planted alone, the covering test files run (``pytest -x -q -rfE -p
no:randomly``, 600 s at most), the change reverted with ``git checkout`` before the next.
Results go to ``mutation-audit-round3d.jsonl``.

    python bench/mutation_audit_round3d.py          # all mutants
    python bench/mutation_audit_round3d.py 3 10     # some of them, by number

The mutants were written from the code and the user docs alone, before any test file was
read, and committed as they are. It refuses to start when the package has uncommitted
changes (they would be reverted).
"""

from mutants import run_audit  # bench/mutants.py (the script's own folder)

# the covering test files of each area (chosen by their import lines after the mutants
# were committed)
T_TIMED = "tests/cruise/test_timed_wind.py tests/weather/test_solve.py tests/weather/test_whole_flight.py tests/weather/test_audit_round3b.py tests/weather/test_audit_round3c.py"
T_INTEGRATE = "tests/cruise/test_timed_wind.py tests/cruise/test_wind.py tests/weather/test_solve.py"
T_GENERAL = "tests/cruise/test_timed_wind.py tests/cruise/test_general.py tests/cruise/test_general_properties.py tests/weather/test_solve.py tests/weather/test_whole_flight.py"
T_HOVER = "tests/flight/test_whole.py tests/flight/test_audit_round3b.py tests/flight/test_audit_round3c.py tests/flight/test_profile_identities.py tests/test_reference_whole.py tests/cli/test_whole_flight_cli.py"
T_WHOLE = "tests/flight/test_whole.py tests/flight/test_against_reference.py tests/flight/test_audit_round3.py tests/flight/test_audit_round3b.py tests/flight/test_audit_round3c.py tests/flight/test_profile_identities.py tests/test_reference_whole.py tests/cli/test_whole_flight_cli.py tests/cli/test_audit_round3.py tests/reports/test_audit_round3b.py tests/reports/test_audit_round3c.py tests/weather/test_whole_flight.py tests/weather/test_audit_round3c.py"
T_BATTERY = "tests/cruise/test_general.py tests/cruise/test_general_properties.py tests/cruise/test_reference_battery.py tests/flight/test_audit_round3b.py tests/flight/test_audit_round3c.py tests/reports/test_audit_round3c.py tests/cli/test_battery_configs.py tests/sweep/test_battery_sweep.py"
T_WFLIGHT = "tests/weather/test_whole_flight.py tests/weather/test_audit_round3b.py tests/weather/test_audit_round3c.py"
T_WRUN = "tests/weather/test_whole_flight.py tests/weather/test_solve.py tests/weather/test_audit_round3b.py tests/weather/test_audit_round3c.py"
T_CONFIG = "tests/config/test_audit_round3.py tests/config/test_models.py tests/cli/test_whole_flight_cli.py tests/cli/test_bad_configs.py tests/cli/test_likely_mistakes.py"
T_CASES = "tests/sweep/test_spec.py tests/sweep/test_run.py tests/sweep/test_faults.py tests/sweep/test_batch.py --deselect tests/sweep/test_faults.py::test_ctrl_c_stops_within_seconds_and_says_what_was_kept"  # that test failed on the clean package here (the sweep ended before the signal: a timing test on 2 shared cores)

F = "docopt_cli/flight/"
W = "docopt_cli/weather/"
M = [
    # -- model.py: TimedWind (physics: the wind in time) ----------------------------------------
    ("timed wind: the time fraction measured from the later valid time", "docopt_cli/model.py",
     "            f = (time - t[k]) / (t[k + 1] - t[k])",
     "            f = (t[k + 1] - time) / (t[k + 1] - t[k])", "T_TIMED"),
    ("timed wind, arrays: no interpolation in time (k1 = k)", "docopt_cli/model.py",
     "        k1 = np.minimum(k + 1, len(t) - 1)",
     "        k1 = np.minimum(k, len(t) - 1)", "T_TIMED"),
    ("timed wind shifted: later added to the times, not taken off", "docopt_cli/model.py",
     "                         time=np.asarray(self.time) - time,",
     "                         time=np.asarray(self.time) + time,", "T_TIMED"),
    # -- cruise/integrate.py, general.py: the timed paths (physics) ------------------------------
    ("paper cruise, timed wind: time's rate by the airspeed, not the ground speed", "docopt_cli/cruise/integrate.py",
     "return v, (-k.s * d / vg, _costate_rate(k, v, w, lam) / vg + extra, 1.0 / vg)",
     "return v, (-k.s * d / vg, _costate_rate(k, v, w, lam) / vg + extra, 1.0 / v)", "T_INTEGRATE"),
    ("general cruise, timed wind: J_Q read as the time (y[3] for y[4])", "docopt_cli/cruise/general.py",
     "hw, cw = at(0.5 * (lo + hi) if piecewise else x, y[4] if timed else 0.0)",
     "hw, cw = at(0.5 * (lo + hi) if piecewise else x, y[3] if timed else 0.0)", "T_GENERAL"),
    ("fly_general, timed wind: the DOC read as the time (y[3] for y[2])", "docopt_cli/cruise/general.py",
     "            wind.scalar(x, y[2]) if wind.timed else wind.at(x)",
     "            wind.scalar(x, y[3]) if wind.timed else wind.at(x)", "T_GENERAL"),
    # -- flight/vertical.py: the hover in time (physics) -----------------------------------------
    ("hover RK4: the second stage at the full step's charge", F + "vertical.py",
     "            i2, e2 = draw(q_end - 0.5 * h * i1)",
     "            i2, e2 = draw(q_end - h * i1)", "T_HOVER"),
    ("hover energy: the terminal power for the chemical", F + "vertical.py",
     "        return i_q, v_q * i_q",
     "        return i_q, p_e", "T_HOVER"),
    ("hover fuel divided by g (a weight taken as a mass)", F + "vertical.py",
     "    fuel = s * weight * duration",
     "    fuel = s * weight * duration / g", "T_HOVER"),
    # -- flight/whole.py: rows, time-dependent wind, verdicts ------------------------------------
    ("profile rows: the circuit at the phase's first charge (the fixed bug back)", F + "whole.py",
     "        states = [battery.state(float(q)) for q in p.charge]",
     "        states = [battery.state(float(p.charge[0])) for q in p.charge]", "T_WHOLE"),
    ("cruise's timed wind from the hover's end, not the climb's", F + "whole.py",
     "        cruise_problem = cruise_of(length, w2, q2, reserve, m.fuel_reserve + need_fuel, x1,\n                                   t_top)",
     "        cruise_problem = cruise_of(length, w2, q2, reserve, m.fuel_reserve + need_fuel, x1,\n                                   t_hover)", "T_WHOLE"),
    ("climb's wind at the departure time, not after the hover", F + "whole.py",
     "plan.min_vertical_rate, _wind_at(m.wind, 0.5 * x1, t_hover),",
     "plan.min_vertical_rate, _wind_at(m.wind, 0.5 * x1, 0.0),", "T_WHOLE"),
    ("a timed wind shifted only when the offset is not zero", F + "whole.py",
     "        return wind.shifted(offset, later) if offset or later else wind",
     "        return wind.shifted(offset, later) if offset else wind", "T_WHOLE"),
    ("candidate at the floor not flown", F + "whole.py",
     "        if float(h) < floor:",
     "        if float(h) <= floor:", "T_WHOLE"),
    ("cruise at exactly the ceiling refused", F + "whole.py",
     "    if ac.ceiling is not None and hc > ac.ceiling:",
     "    if ac.ceiling is not None and hc >= ac.ceiling:", "T_WHOLE"),
    # -- battery.py (physics and a limit's verdict) ----------------------------------------------
    ("dI/dV of the discharge current: sign", "docopt_cli/battery.py",
     "    return 1.0 / den, -current / den, current * current / den",
     "    return 1.0 / den, current / den, current * current / den", "T_BATTERY"),
    ("capacity from energy at the empty voltage, not the mean", "docopt_cli/battery.py",
     "    return energy / open_circuit_voltage.mean()",
     "    return energy / open_circuit_voltage.values[0]", "T_BATTERY"),
    ("dR/dQ not per coulomb", "docopt_cli/battery.py",
     "        return v, dv / self.charge_capacity, r, dr / self.charge_capacity",
     "        return v, dv / self.charge_capacity, r, dr", "T_BATTERY"),
    ("matched load skipped as past itself (>= for >)", "docopt_cli/battery.py",
     "        if resistance > 0.0 and i > 0.5 * voltage / resistance:",
     "        if resistance > 0.0 and i >= 0.5 * voltage / resistance:", "T_BATTERY"),
    ("a pack with a voltage floor called ideal", "docopt_cli/battery.py",
     "                and self.min_voltage is None)",
     "                )", "T_BATTERY"),
    # -- weather/flight.py, run.py ---------------------------------------------------------------
    ("phase air: the time read from the distances", W + "flight.py",
     "            t = np.interp(h, at[0], at[2])",
     "            t = np.interp(h, at[0], at[1])", "T_WFLIGHT"),
    ("weather flight: a failed flight with rows goes another round", W + "flight.py",
     "        if not sol.success or not len(sol.distance):",
     "        if not sol.success and not len(sol.distance):", "T_WFLIGHT"),
    ("weather flight's failure with rows called unsettled", W + "run.py",
     "    if not result.success and len(result.solution.distance) and result.solution.success:",
     "    if not result.success and len(result.solution.distance):", "T_WRUN"),
    # -- config/flight.py: the whole flight's checks -------------------------------------------
    ("candidates counted without the first (one too many allowed)", "docopt_cli/config/flight.py",
     "        if (high - low) / self.step + 1 > MAX_CANDIDATES:",
     "        if (high - low) / self.step > MAX_CANDIDATES:", "T_CONFIG"),
    ("a list of one cruise altitude accepted", "docopt_cli/config/flight.py",
     "        if not 2 <= len(value) <= MAX_CANDIDATES:",
     "        if not 1 <= len(value) <= MAX_CANDIDATES:", "T_CONFIG"),
    ("candidates refused when the lowest is below the ends", "docopt_cli/config/flight.py",
     "    elif max(mission.altitude_candidates) < floor:",
     "    elif min(mission.altitude_candidates) < floor:", "T_CONFIG"),
    ("min_vertical_rate accepted with profile: cruise", "docopt_cli/config/flight.py",
     '                  "reserve", "min_vertical_rate")',
     '                  "reserve")', "T_CONFIG"),
    ("arrival with neither form accepted", "docopt_cli/config/flight.py",
     "        if (self.flight_time is not None) == window:",
     "        if self.flight_time is not None and window:", "T_CONFIG"),
    ("custom reserve with only one of minutes and speed", "docopt_cli/config/flight.py",
     "            if self.minutes is None or self.speed is None:",
     "            if self.minutes is None and self.speed is None:", "T_CONFIG"),
    # -- sweep/cases.py -------------------------------------------------------------------------
    ("an invalid case's problems without its label", "docopt_cli/sweep/cases.py",
     '        raise CaseInvalid([f"{label}: {line}" for line in exc.problems]) from None',
     "        raise CaseInvalid(exc.problems) from None", "T_CASES"),
]
M = [(name, path, old, new, globals()[tests]) for name, path, old, new, tests in M]


def main():
    run_audit(M, "mutation-audit-round3d.jsonl")


if __name__ == "__main__":
    main()
