# ruff: noqa: E501  (the mutants are one line each, as they are planted)
"""The third round's third mutation audit (docs/mutation-audit.md, "Round three, third
audit"): new mutants, independent of bench/mutation_audit_round3.py's and
bench/mutation_audit_round3b.py's (no line either of them mutates), of the whole flight
(flight/: climb, descent, hover, reserves, arrival), the weather (weather/: interpolation,
reading, route, whole flight, ensemble), the general cruise's battery model and wear
(cruise/general.py, battery.py, config/battery.py), the city readers and memory estimate
(geo/), the sweep's task size and messages, quantities, and the summaries (reports/).

The mechanism is the earlier audits' (bench/mutants.py): each mutant is a one-line change
of the package, planted alone, the covering test files run (``pytest -x -q -rfE -p
no:randomly``, 600 s at most), the change reverted with ``git checkout`` before the next.
Results go to ``mutation-audit-round3c.jsonl``.

    python bench/mutation_audit_round3c.py          # all mutants
    python bench/mutation_audit_round3c.py 3 10     # some of them, by number
    python bench/mutation_audit_round3c.py --new 3  # with the third audit's new tests only

The mutants were written from the code and the user docs alone, before any test file was
read, and committed as they are. It refuses to start when the package has uncommitted
changes (they would be reverted).
"""

from mutants import run_audit  # bench/mutants.py (the script's own folder)

# the covering test files of each area (chosen by their import lines after the mutants
# were committed)
T_VERT = "tests/flight/test_whole.py tests/flight/test_against_reference.py tests/flight/test_audit_round3.py tests/flight/test_audit_round3b.py tests/cli/test_audit_round3.py tests/cli/test_whole_flight_cli.py tests/reports/test_audit_round3b.py"
T_WHOLE = "tests/flight/test_whole.py tests/flight/test_against_reference.py tests/flight/test_audit_round3.py tests/flight/test_audit_round3b.py tests/cli/test_audit_round3.py tests/cli/test_whole_flight_cli.py tests/reports/test_audit_round3b.py"
T_MISSION = "tests/flight/test_whole.py tests/flight/test_against_reference.py tests/flight/test_audit_round3.py tests/flight/test_audit_round3b.py tests/cli/test_audit_round3.py tests/cli/test_whole_flight_cli.py tests/reports/test_audit_round3b.py"
T_RESERVE = "tests/flight/test_whole.py tests/flight/test_against_reference.py tests/flight/test_audit_round3.py tests/flight/test_audit_round3b.py tests/cli/test_audit_round3.py tests/cli/test_whole_flight_cli.py tests/reports/test_audit_round3b.py"
T_GRID = "tests/weather/test_grid.py tests/weather/test_read.py tests/weather/test_audit_round3b.py"
T_ROUTE = "tests/weather/test_solve.py tests/weather/test_ensemble.py tests/weather/test_sweep.py tests/weather/test_audit_round3b.py"
T_WFLIGHT = "tests/weather/test_whole_flight.py tests/weather/test_audit_round3b.py"
T_READ = "tests/weather/test_read.py tests/weather/test_grid.py tests/weather/test_audit_round3b.py"
T_ENSEMBLE = "tests/weather/test_ensemble.py"
T_WCONFIG = "tests/weather/test_read.py tests/weather/test_solve.py tests/weather/test_plan.py tests/weather/test_audit_round3b.py"
T_GENERAL = "tests/cruise/test_general.py tests/cruise/test_general_properties.py tests/cruise/test_past_fuel_price.py tests/cli/test_battery_configs.py"
T_BATTERY = "tests/cruise/test_general.py tests/cruise/test_general_properties.py tests/cruise/test_past_fuel_price.py tests/cli/test_battery_configs.py tests/flight/test_audit_round3b.py"
T_CBATTERY = "tests/cli/test_battery_configs.py tests/config/test_models.py tests/cli/test_bad_configs.py"
T_MEMORY = "tests/geo/test_memory.py tests/geo/test_audit_round3b.py"
T_FEATURES = "tests/geo/test_features.py tests/geo/test_audit_round3.py tests/geo/test_audit_round3b.py tests/geo/test_memory.py tests/cli/test_reader_properties.py tests/cli/test_hostile_readers.py"
T_LOAD = "tests/geo/test_features.py tests/geo/test_audit_round3.py tests/geo/test_gap_geo.py tests/cli/test_real_cities.py"
T_OSM = "tests/geo/test_osm.py tests/geo/test_audit_round3.py"
T_SWEEP = "tests/sweep/test_run.py tests/sweep/test_faults.py tests/sweep/test_audit_round3b.py tests/sweep/test_spec.py tests/sweep/test_resume.py"
T_QUANT = "tests/config/test_quantities.py tests/config/test_gap_units.py tests/config/test_memory_size.py tests/config/test_audit_round3.py tests/cli/test_whole_flight_cli.py"
T_SUMMARY = "tests/reports/test_reports.py tests/reports/test_gap_reports.py tests/reports/test_audit_round3b.py tests/cli/test_audit_round3.py tests/cli/test_whole_flight_cli.py tests/cli/test_battery_configs.py tests/cli/test_plot_wind_arrow.py"
#: the third audit's new tests, one file a package folder (run alone with --new)
NEW = {"flight": "tests/flight/test_audit_round3c.py", "weather": "tests/weather/test_audit_round3c.py",
       "geo": "tests/geo/test_audit_round3c.py", "sweep": "tests/sweep/test_audit_round3c.py",
       "reports": "tests/reports/test_audit_round3c.py"}

F = "docopt_cli/flight/"
W = "docopt_cli/weather/"
G = "docopt_cli/geo/"
M = [
    # -- flight/vertical.py: climb, descent, hover --------------------------------------------
    ("climb's stall speed without its margin", F + "vertical.py",
     "            ac.stall_margin * (2.0 * self.w / (self.rho * ac.wing_area * ac.cl_max)) ** 0.5",
     "            (2.0 * self.w / (self.rho * ac.wing_area * ac.cl_max)) ** 0.5", "T_VERT"),
    ("battery's power bound without the efficiency", F + "vertical.py",
     "pb = ac.electrical_efficiency * p_lim / ac.hybridization",
     "pb = p_lim / ac.hybridization", "T_VERT"),
    ("idle glide without the induced drag", F + "vertical.py",
     "                c = d0 + k + wave",
     "                c = d0 + wave", "T_VERT"),
    ("layer's ground speed in a crosswind: headwind added", F + "vertical.py",
     "vg = np.sqrt(np.maximum(horizontal ** 2 - self.cw ** 2, 0.0)) - self.hw",
     "vg = np.sqrt(np.maximum(horizontal ** 2 - self.cw ** 2, 0.0)) + self.hw", "T_VERT"),
    ("layer's fuel per metre of altitude, not per second", F + "vertical.py",
     'dw = np.where(below, layers.s * out["thrust"].ravel() * dt, 0.0)',
     'dw = np.where(below, layers.s * out["thrust"].ravel() * dh, 0.0)', "T_VERT"),
    ("hover energy at the terminals, not chemical", F + "vertical.py",
     "    energy = voc * current * duration",
     "    energy = (voc - current * r) * current * duration", "T_VERT"),
    ("climb's rate limit named on the power's bound", F + "vertical.py",
     'names.append("max_climb_rate" if which[k] == 0 else',
     'names.append("max_climb_rate" if which[k] == 1 else', "T_VERT"),
    # -- flight/whole.py ------------------------------------------------------------------------
    ("junction's coulomb price: + J_Q", F + "whole.py",
     "    mu = (costs.electricity + costs.battery_wear) * voc - jq",
     "    mu = (costs.electricity + costs.battery_wear) * voc + jq", "T_WHOLE"),
    ("descent from the cruise's initial weight", F + "whole.py",
     'descent = vertical_phase(problem, "descent", hc, h_b, float(sol.weight[-1]),',
     'descent = vertical_phase(problem, "descent", hc, h_b, float(sol.weight[0]),', "T_WHOLE"),
    ("landing hover for the take-off's time", F + "whole.py",
     '"hover_landing", plan.destination_elevation, hover.landing, 0.0,',
     '"hover_landing", plan.destination_elevation, hover.takeoff, 0.0,', "T_WHOLE"),
    ("no-cruise verdict against an empty battery, not the reserve", F + "whole.py",
     "if q_land < m.reserve_charge - 1e-9 * battery_of(problem).charge_capacity:",
     "if q_land < -1e-9 * battery_of(problem).charge_capacity:", "T_WHOLE"),
    ("no-cruise descent from the take-off state", F + "whole.py",
     'descent = vertical_phase(problem, "descent", hc, h_b, w2, q2,',
     'descent = vertical_phase(problem, "descent", hc, h_b, w1, q1,', "T_WHOLE"),
    ("phases' terminal voltage: + I R", F + "whole.py",
     'rows["voltage"].append(voc - cur * r)',
     'rows["voltage"].append(voc + cur * r)', "T_WHOLE"),
    # -- flight/mission.py ------------------------------------------------------------------------
    ("fuel left at landing in newtons less kilograms", F + "mission.py",
     "return float(sol.weight[-1]) / g - floor",
     "return float(sol.weight[-1]) - floor", "T_MISSION"),
    ("arrival verdict: the slowest flight as the earliest", F + "mission.py",
     'earliest=f"takes {_hms(fast.flight_time)}" if fast.success else',
     'earliest=f"takes {_hms(slow.flight_time)}" if fast.success else', "T_MISSION"),
    ("arrival cost at the implied time price", F + "mission.py",
     '"arrival_cost_usd": repriced.doc_usd - free.doc_usd,',
     '"arrival_cost_usd": sol.doc_usd - free.doc_usd,', "T_MISSION"),
    ("contingency fuel in newtons", F + "mission.py",
     "fuel_floor + (flight.fuel_weight + reserve.contingency * trip_w) / g, flight)",
     "fuel_floor + flight.fuel_weight / g + reserve.contingency * trip_w, flight)", "T_MISSION"),
    # -- flight/reserve.py ------------------------------------------------------------------------
    ("holding speed's floor without the stall margin", F + "reserve.py",
     "    lo = ac.stall_margin * math.sqrt(2 * weight / (rho * ac.wing_area * ac.cl_max)) \\",
     "    lo = math.sqrt(2 * weight / (rho * ac.wing_area * ac.cl_max)) \\", "T_RESERVE"),
    ("endurance: fuel's energy per newton times g", F + "reserve.py",
     "fuel_power = ac.fuel_heating_value / problem.mission.gravity",
     "fuel_power = ac.fuel_heating_value * problem.mission.gravity", "T_RESERVE"),
    ("reserve's battery power times the efficiency", F + "reserve.py",
     "return ac.hybridization * drag(v, w) * v / ac.electrical_efficiency",
     "return ac.hybridization * drag(v, w) * v * ac.electrical_efficiency", "T_RESERVE"),
    ("rule's reserve: alternate and contingency swapped", F + "reserve.py",
     "return cls(rule, mins * 60.0, how, alternate, contingency, holding_altitude,",
     "return cls(rule, mins * 60.0, how, contingency, alternate, holding_altitude,", "T_RESERVE"),
    # -- weather/ -----------------------------------------------------------------------------------
    ("periodic grid: no column across the seam", W + "grid.py",
     "i1 = (i + 1) % nlon if self.periodic else np.minimum(i + 1, nlon - 1)",
     "i1 = np.minimum(i + 1, nlon - 1)", "T_GRID"),
    ("outside only when below and above", W + "grid.py",
     "outside = (value < lo - 1e-9 * max(1.0, abs(lo))) | (value > hi + 1e-9 * max(1.0, abs(hi)))",
     "outside = (value < lo - 1e-9 * max(1.0, abs(lo))) & (value > hi + 1e-9 * max(1.0, abs(hi)))", "T_GRID"),
    ("geopotential of the geometric altitude", W + "grid.py",
     "target = STANDARD_GRAVITY * np.asarray(geopotential_altitude(h))",
     "target = STANDARD_GRAVITY * np.asarray(h)", "T_GRID"),
    ("samples: a cell per sample times four", W + "route.py",
     "step = min(s for s in (dlon, dlat, 180.0) if s > 0) * 111_195.0 / per_cell",
     "step = min(s for s in (dlon, dlat, 180.0) if s > 0) * 111_195.0 * per_cell", "T_ROUTE"),
    ("still-air failure reported as settled", W + "route.py",
     "return WeatherSolve(calm, solution, along, 0, math.nan, False,",
     "return WeatherSolve(calm, solution, along, 0, math.nan, True,", "T_ROUTE"),
    ("descent's times not reversed with its altitudes", W + "flight.py",
     "a, d, t = self.altitude[rows][::-1], self.distance[rows][::-1], self.time[rows][::-1]",
     "a, d, t = self.altitude[rows][::-1], self.distance[rows][::-1], self.time[rows]", "T_WFLIGHT"),
    ("kPa as hPa", W + "read.py",
     '"mb": 100.0, "kpa": 1000.0}',
     '"mb": 100.0, "kpa": 100.0}', "T_READ"),
    ("implausible only when both ends are", W + "read.py",
     "if values.min() < lo or values.max() > hi:",
     "if values.min() < lo and values.max() > hi:", "T_READ"),
    ("GRIB data counted in items, not bytes", W + "read.py",
     "total += declared.get(role, var.size * 8) if declared is not None else var.size * 8",
     "total += declared.get(role, var.size * 8) if declared is not None else var.size", "T_READ"),
    ("ensemble spread with ddof 1", W + "ensemble.py",
     '"std": float(x.std())',
     '"std": float(x.std(ddof=1))', "T_ENSEMBLE"),
    ("air density refused with a file's wind, not its temperature", W + "config.py",
     'if m.air_density is not None and "t" in source.names:',
     'if m.air_density is not None and "u" in source.names:', "T_WCONFIG"),
    # -- cruise/general.py, battery.py, config/battery.py ---------------------------------------
    ("Woehler slope in the final charge: sign", "docopt_cli/cruise/general.py",
     "return wear, -slope / cap",
     "return wear, slope / cap", "T_GENERAL"),
    ("dD/dW of the polar halved", "docopt_cli/cruise/general.py",
     "return par + ind, 2.0 * (par - ind) / v, 2.0 * ind / w, 0.0",
     "return par + ind, 2.0 * (par - ind) / v, ind / w, 0.0", "T_GENERAL"),
    ("power limit at a current: chemical, not terminal", "docopt_cli/battery.py",
     "        p = (voltage - resistance * i) * i",
     "        p = voltage * i", "T_BATTERY"),
    ("table's mean by the left end of each piece", "docopt_cli/battery.py",
     "return sum(0.5 * (y[i] + y[i + 1]) * (x[i + 1] - x[i]) for i in range(len(x) - 1))",
     "return sum(y[i] * (x[i + 1] - x[i]) for i in range(len(x) - 1))", "T_BATTERY"),
    ("state of charge checked at one end only", "docopt_cli/config/battery.py",
     "if soc[0] != 0.0 or soc[-1] != 1.0:",
     "if soc[0] != 0.0 and soc[-1] != 1.0:", "T_CBATTERY"),
    # -- geo/ ---------------------------------------------------------------------------------------
    ("XML extracts weighed as PBF", G + "memory.py",
     'pbf = str(path).lower().endswith(".pbf")',
     'pbf = str(path).lower().endswith(".osm")', "T_MEMORY"),
    ("osmium's fixed part without an extract", G + "memory.py",
     "base = OSM_BASE_BYTES if osm else 0.0",
     "base = OSM_BASE_BYTES", "T_MEMORY"),
    ("a ring of three positions accepted", G + "features.py",
     "if not isinstance(coords, list) or len(coords) < 4:",
     "if not isinstance(coords, list) or len(coords) < 3:", "T_FEATURES"),
    ("geographic check with longitude and latitude swapped", G + "features.py",
     "check_lonlat(ring[:, 0], ring[:, 1], out.ids[k])",
     "check_lonlat(ring[:, 1], ring[:, 0], out.ids[k])", "T_FEATURES"),
    ("a zone whose floor is its ceiling refused", G + "load.py",
     "if floor[k] > ceiling[k]:",
     "if floor[k] >= ceiling[k]:", "T_LOAD"),
    ("an OSM triangle dropped", G + "osm.py",
     "if len(ring) >= 4 and np.isfinite(ring).all():",
     "if len(ring) > 4 and np.isfinite(ring).all():", "T_OSM"),
    # -- sweep, quantities, reports -----------------------------------------------------------------
    ("solve task size rounded down", "docopt_cli/sweep/run.py",
     "return max(1, min(MAX_SOLVE_TASK, math.ceil(cases / (4 * slots))))",
     "return max(1, min(MAX_SOLVE_TASK, math.floor(cases / (4 * slots))))", "T_SWEEP"),
    ("'... and 0 more' at exactly ten invalid cases", "docopt_cli/sweep/run.py",
     "if len(problems) > MAX_PROBLEMS_SHOWN:",
     "if len(problems) >= MAX_PROBLEMS_SHOWN:", "T_SWEEP"),
    ("memory size with a plus sign read", "docopt_cli/config/quantities.py",
     'if digits[0] in "+-" or len(exponent.lstrip("+-")) > MEMORY_EXPONENT_DIGITS or \\',
     'if digits[0] == "-" or len(exponent.lstrip("+-")) > MEMORY_EXPONENT_DIGITS or \\', "T_QUANT"),
    ("flight levels of two digits only", "docopt_cli/config/quantities.py",
     '_FLIGHT_LEVEL = re.compile(r"FL\\s*(\\d{1,3})", re.IGNORECASE)',
     '_FLIGHT_LEVEL = re.compile(r"FL\\s*(\\d{1,2})", re.IGNORECASE)', "T_QUANT"),
    ("drag-divergence warning past the critical Mach", "docopt_cli/reports/summary.py",
     "if rise is not None and rise > KORN_OFFSET:",
     "if rise is not None and rise > 0.0:", "T_SUMMARY"),
    ("a limit's run ends one sample late", "docopt_cli/reports/summary.py",
     'out.append({"limit": prev, "from_m": float(r[start]), "to_m": float(r[i - 1])})',
     'out.append({"limit": prev, "from_m": float(r[start]), "to_m": float(r[i])})', "T_SUMMARY"),
    ("least voltage taken at the last sample", "docopt_cli/reports/summary.py",
     '"min_voltage_v": float(volts.min()) if volts.size else None,',
     '"min_voltage_v": float(volts[-1]) if volts.size else None,', "T_SUMMARY"),
]
M = [(name, path, old, new, globals()[tests]) for name, path, old, new, tests in M]


def _new_tests(path: str) -> str:
    """The third audit's test file of the module's package folder."""
    return NEW[path.split("/")[1]]


def main():
    run_audit(M, "mutation-audit-round3c.jsonl", new_tests=_new_tests)


if __name__ == "__main__":
    main()
