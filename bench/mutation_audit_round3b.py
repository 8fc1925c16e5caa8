# ruff: noqa: E501  (the mutants are one line each, as they are planted)
"""The third round's second mutation audit (docs/mutation-audit.md, "Round three, second
audit"): new mutants, independent of bench/mutation_audit_round3.py's, of the whole flight
(flight/), the weather (weather/), the city's memory estimate, cache key and streaming reader
(geo/), and the sweep's task ramp and validation, memory sizes and the summary's warnings.

The mechanism is bench/mutation_audit_round3.py's: each mutant is a one-line change of the
package, planted alone, the test files that import its module run (``pytest -x -q -p
no:randomly``, 600 s at most), the change reverted with ``git checkout`` before the next.
Results go to ``mutation-audit-round3b.jsonl`` (one JSON row a mutant: file:line, caught or
not, the first failing test; ``hang`` where the timeout ended the run).

    python bench/mutation_audit_round3b.py          # all mutants
    python bench/mutation_audit_round3b.py 3 10     # some of them, by number
    python bench/mutation_audit_round3b.py --new 3  # with the second audit's new tests only

The mutants were written from the code and the user docs alone, before any test file was
read. It refuses to start when the package has uncommitted changes (they would be reverted).
"""

from mutants import run_audit  # bench/mutants.py (the script's own folder)

# the test files that import each module (chosen by their import lines, not their bodies;
# chosen after the mutants were committed)
T_ROOTS = "tests/flight/test_whole.py tests/flight/test_against_reference.py tests/flight/test_audit_round3.py tests/cli/test_audit_round3.py tests/cli/test_whole_flight_cli.py"
T_VERT = "tests/flight/test_whole.py tests/flight/test_against_reference.py tests/flight/test_audit_round3.py tests/cli/test_audit_round3.py tests/cli/test_whole_flight_cli.py"
T_WHOLE = "tests/flight/test_whole.py tests/flight/test_against_reference.py tests/flight/test_audit_round3.py tests/cli/test_audit_round3.py tests/cli/test_whole_flight_cli.py"
T_MISSION = "tests/flight/test_whole.py tests/flight/test_against_reference.py tests/flight/test_audit_round3.py tests/cli/test_audit_round3.py tests/cli/test_whole_flight_cli.py"
T_RESERVE = "tests/flight/test_whole.py tests/flight/test_against_reference.py tests/flight/test_audit_round3.py tests/cli/test_audit_round3.py tests/cli/test_whole_flight_cli.py"
T_GRID = "tests/weather/test_grid.py tests/weather/test_read.py"
T_ROUTE = "tests/weather/test_solve.py tests/weather/test_ensemble.py tests/weather/test_sweep.py"
T_WFLIGHT = "tests/weather/test_whole_flight.py"
T_READ = "tests/weather/test_read.py tests/weather/test_grid.py"
T_WRUN = "tests/weather/test_solve.py tests/weather/test_whole_flight.py tests/weather/test_ensemble.py"
T_WCONFIG = "tests/weather/test_read.py tests/weather/test_solve.py tests/weather/test_plan.py"
T_MEMORY = "tests/geo/test_memory.py"
T_BUILD = "tests/geo/test_city_cache.py tests/geo/test_gap_geo.py tests/geo/test_memory.py"
T_FEATURES = "tests/geo/test_features.py tests/geo/test_audit_round3.py tests/geo/test_memory.py tests/cli/test_reader_properties.py"
T_SWEEP = "tests/sweep/test_faults.py tests/sweep/test_run.py"
T_QUANT = "tests/config/test_memory_size.py tests/config/test_quantities.py tests/config/test_gap_units.py tests/config/test_audit_round3.py"
T_SUMMARY = "tests/cli/test_whole_flight_cli.py tests/cli/test_audit_round3.py tests/cruise/test_wind.py tests/cli/test_plot_wind_arrow.py"
#: the second audit's new tests, one file a package folder (run alone with --new)
NEW = {"flight": "tests/flight/test_audit_round3b.py", "weather": "tests/weather/test_audit_round3b.py",
       "geo": "tests/geo/test_audit_round3b.py", "sweep": "tests/sweep/test_audit_round3b.py",
       "config": "tests/config/test_audit_round3b.py", "reports": "tests/reports/test_audit_round3b.py"}

F = "docopt_cli/flight/"
W = "docopt_cli/weather/"
G = "docopt_cli/geo/"
M = [
    # -- flight/ ---------------------------------------------------------------------------
    ("illinois starts from the worse end", F + "roots.py",
     "best, f_best = (a, fa) if abs(fa) < abs(fb) else (b, fb)",
     "best, f_best = (a, fa) if abs(fa) > abs(fb) else (b, fb)", "T_ROOTS"),
    ("hover verdict on shaft power, not the battery's", F + "vertical.py",
     "    if p_e > p_lim:\n",
     "    if power > p_lim:\n", "T_VERT"),
    ("blocked layer verdict needs both conditions", F + "vertical.py",
     "if bad.size and (same or k == blocked):",
     "if bad.size and (same and k == blocked):", "T_VERT"),
    ("infeasible altitude at the layer's top edge", F + "vertical.py",
     "raise PhaseInfeasible(name, float(edges[k]), _why(layers, climb, k))",
     "raise PhaseInfeasible(name, float(edges[k + 1]), _why(layers, climb, k))", "T_VERT"),
    ("descent thrust with the weight's component added", F + "vertical.py",
     "t = d + self.w * sin if self.climb else np.maximum(d - self.w * sin, 0.0)",
     "t = d + self.w * sin if self.climb else np.maximum(d + self.w * sin, 0.0)", "T_VERT"),
    ("horizontal speed without cos(gamma)", F + "vertical.py",
     "        horizontal = v * cos\n",
     "        horizontal = v\n", "T_VERT"),
    ("glide kink labelled min_vertical_rate", F + "vertical.py",
     'names.append("idle_thrust")  # the thrust\'s floor: no regeneration',
     'names.append("min_vertical_rate")  # the thrust\'s floor: no regeneration', "T_VERT"),
    ("hover battery verdict on the take-off charge", F + "whole.py",
     "    if q1 < m.reserve_charge:\n",
     "    if q0 < m.reserve_charge:\n", "T_WHOLE"),
    ("flight battery verdict before the climb's draw", F + "whole.py",
     "        if reserve > q2:\n",
     "        if reserve > q1:\n", "T_WHOLE"),
    ("phases_unsettled verdict inverted", F + "whole.py",
     "        if sol.has_profile:\n",
     "        if not sol.has_profile:\n", "T_WHOLE"),
    ("no-cruise landing charge at the hover's start", F + "whole.py",
     "q_land = float(landing.charge[-1]) if landing else q_d",
     "q_land = float(landing.charge[0]) if landing else q_d", "T_WHOLE"),
    ("all infeasible: the last candidate's failure", F + "whole.py",
     "        first = first or sol\n",
     "        first = sol\n", "T_WHOLE"),
    ("arrival window: the wrong edge as target", F + "mission.py",
     "target = lo if t_free < lo else hi",
     "target = hi if t_free < lo else lo", "T_MISSION"),
    ("reserve minutes converted twice", F + "reserve.py",
     "duration = reserve.minutes + reserve.alternate / v0",
     "duration = reserve.minutes * 60.0 + reserve.alternate / v0", "T_RESERVE"),
    ("holding altitude without the destination's elevation", F + "reserve.py",
     "altitude = destination_elevation + reserve.holding_altitude if holding else cruise_altitude",
     "altitude = reserve.holding_altitude if holding else cruise_altitude", "T_RESERVE"),
    # -- weather/ --------------------------------------------------------------------------
    ("latitude weights swapped", W + "grid.py",
     "for jj, wy in ((j, 1 - fy), (j1, fy)):",
     "for jj, wy in ((j, fy), (j1, 1 - fy)):", "T_GRID"),
    ("linear in pressure, not its logarithm", W + "grid.py",
     'k, fz = _cell(np.log(var.pressure), np.log(p), "pressure", hold_edges, self, name)',
     'k, fz = _cell(np.log(var.pressure), p, "pressure", hold_edges, self, name)', "T_GRID"),
    ("held longitude: the farther edge", W + "grid.py",
     "x = np.where(beyond, np.where(to_east_edge <= to_west_edge, grid[-1], lo), x)",
     "x = np.where(beyond, np.where(to_east_edge <= to_west_edge, lo, grid[-1]), x)", "T_GRID"),
    ("speed of sound without gamma", W + "grid.py",
     "return np.sqrt(HEAT_CAPACITY_RATIO * GAS_CONSTANT_AIR * np.asarray(temperature,",
     "return np.sqrt(GAS_CONSTANT_AIR * np.asarray(temperature,", "T_GRID"),
    ("course from the back azimuth unturned", W + "route.py",
     "course = np.radians(np.mod(np.asarray(back) + 180.0, 360.0))",
     "course = np.radians(np.mod(np.asarray(back), 360.0))", "T_ROUTE"),
    ("samples: min for max", W + "route.py",
     "n = int(min(most, max(least, math.ceil(length / step) + 1)))",
     "n = int(min(most, min(least, math.ceil(length / step) + 1)))", "T_ROUTE"),
    ("a failed round reported as settled", W + "route.py",
     "            return WeatherSolve(current, solution, along, rounds, math.nan, False,",
     "            return WeatherSolve(current, solution, along, rounds, math.nan, True,", "T_ROUTE"),
    ("crosswind sign in the phases' air", W + "flight.py",
     "right = c.east * np.cos(course) - c.north * np.sin(course)",
     "right = c.east * np.cos(course) + c.north * np.sin(course)", "T_WFLIGHT"),
    ("knots as miles per hour", W + "read.py",
     '"knots": 1852.0 / 3600.0,',
     '"knots": 1609.344 / 3600.0,', "T_READ"),
    ("Celsius subtracted", W + "read.py",
     "return values + TEMPERATURE_UNITS[key]",
     "return values - TEMPERATURE_UNITS[key]", "T_READ"),
    ("unsettled cruise error on the wrong case", W + "run.py",
     "if not result.success and result.solution.has_profile:",
     "if not result.success and not result.solution.has_profile:", "T_WRUN"),
    ("departure outside the times refused only when held", W + "config.py",
     "if not grid.time[0] <= t <= grid.time[-1] and not self.hold_edges:",
     "if not grid.time[0] <= t <= grid.time[-1] and self.hold_edges:", "T_WCONFIG"),
    # -- geo/ ------------------------------------------------------------------------------
    ("feature joint one byte too wide", G + "memory.py",
     "joint = tail + chunk[:8]",
     "joint = tail + chunk[:9]", "T_MEMORY"),
    ("text bytes without the bytes read", G + "memory.py",
     "GEOJSON_TEXT_BYTES * (counted.width + 1) * counted.size",
     "GEOJSON_TEXT_BYTES * counted.width * counted.size", "T_MEMORY"),
    ("peak: min of reading and merging", G + "memory.py",
     "return max(READ_BASE_BYTES + read, MERGE_BASE_BYTES + merge) + osm + base, parts",
     "return min(READ_BASE_BYTES + read, MERGE_BASE_BYTES + merge) + osm + base, parts", "T_MEMORY"),
    ("wide text detected by the astral pattern", G + "memory.py",
     "elif width < 2 and _WIDE.search(chunk):",
     "elif width < 2 and _ASTRAL.search(chunk):", "T_MEMORY"),
    ("cache key without the no-fly zones' file", G + "build.py",
     "for spec in (c.buildings, c.osm, c.no_fly_zones):",
     "for spec in (c.buildings, c.osm):", "T_BUILD"),
    ("a later non-list features member dropped", G + "features.py",
     'if key in _KEPT or key == "features":',
     "if key in _KEPT:", "T_FEATURES"),
    ("features numbered from 1", G + "features.py",
     "        k = 0\n",
     "        k = 1\n", "T_FEATURES"),
    ("trailing data accepted", G + "features.py",
     "    if end != len(text):\n",
     "    if end > len(text):\n", "T_FEATURES"),
    # -- sweep, quantities, summary ---------------------------------------------------------
    ("ramp doubles after one round", "docopt_cli/sweep/run.py",
     "            if rounds >= 2:\n",
     "            if rounds >= 1:\n", "T_SWEEP"),
    ("ramp take swapped", "docopt_cli/sweep/run.py",
     "take = size if n >= size else n",
     "take = n if n >= size else size", "T_SWEEP"),
    ("validation in the parent only with one slot", "docopt_cli/sweep/run.py",
     "if total <= LOCAL_VALIDATION or pool.slots == 1:",
     "if total <= LOCAL_VALIDATION and pool.slots == 1:", "T_SWEEP"),
    ("memory exponent of two digits refused", "docopt_cli/config/quantities.py",
     'len(exponent.lstrip("+-")) > MEMORY_EXPONENT_DIGITS',
     'len(exponent.lstrip("+-")) >= MEMORY_EXPONENT_DIGITS', "T_QUANT"),
    ("MiB as MB", "docopt_cli/config/quantities.py",
     '"mib": 2.0 ** 20,',
     '"mib": 1e6,', "T_QUANT"),
    ("split_number drops the rest's first character", "docopt_cli/config/quantities.py",
     "return None if m is None else (m.group(0), text[m.end():])",
     "return None if m is None else (m.group(0), text[m.end() + 1:])", "T_QUANT"),
    ("ceiling warning at the lowest", "docopt_cli/reports/summary.py",
     "if len(feasible) > 1 and capped and solution.cruise_altitude == max(feasible):",
     "if len(feasible) > 1 and capped and solution.cruise_altitude == min(feasible):", "T_SUMMARY"),
    ("still air null in still air, the DOC in wind", "docopt_cli/reports/summary.py",
     "still_air.has_profile else None) if in_wind else doc",
     "still_air.has_profile else None) if not in_wind else doc", "T_SUMMARY"),
    ("whole-flight null reason on the cruise's case", "docopt_cli/reports/summary.py",
     'is None and bool(getattr(solution, "phases", None)):',
     'is None and not getattr(solution, "phases", None):', "T_SUMMARY"),
    # -- late: written after the test files and the first audit's table were read (five of the
    # flight's mutants above turned out to be the first audit's, rediscovered): not blind,
    # reported apart from the first-pass share ----------------------------------------------
    ("late: contingency from the first sample's draw", F + "mission.py",
     "trip_q = float(sol.charge[0] - sol.charge[-1])",
     "trip_q = float(sol.charge[0] - sol.charge[1])", "T_MISSION"),
    ("late: descent fuel floor times g", F + "whole.py",
     "need_fuel = sum(p.fuel_weight for p in after) / m.gravity",
     "need_fuel = sum(p.fuel_weight for p in after) * m.gravity", "T_WHOLE"),
    ("late: the Mach cap named where it is the higher", F + "vertical.py",
     'cap_name = np.where(mach_cap < cap, "max_mach", cap_name)',
     'cap_name = np.where(mach_cap > cap, "max_mach", cap_name)', "T_VERT"),
    ("late: holding airspeed falls as the weight falls, inverted", F + "reserve.py",
     "return v_land * math.sqrt(w / landing_weight) if holding else cruise_airspeed",
     "return v_land * math.sqrt(landing_weight / w) if holding else cruise_airspeed", "T_RESERVE"),
]
#: the mutants written blind (the first-pass share is over these); the rest are the late ones
BLIND = 44
M = [(name, path, old, new, globals()[tests]) for name, path, old, new, tests in M]


def _new_tests(path: str) -> str:
    """The second audit's test file of the module's package folder."""
    return NEW[path.split("/")[1]]



def main():
    run_audit(M, "mutation-audit-round3b.jsonl", new_tests=_new_tests)


if __name__ == "__main__":
    main()
