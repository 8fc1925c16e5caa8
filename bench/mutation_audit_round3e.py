# ruff: noqa: E501  (the mutants are one line each, as they are planted)
"""The third round's fifth mutation audit (docs/mutation-audit.md, "Round three, fifth
audit"): new mutants spread over the package like a real bug population, weighted toward the
code of the last two rounds: the physics and numerics (the battery's capacity and circuit, the
Woehler wear, the reserve flight by rule, the general model's battery bound, terminal voltage
and wear slope, the Korn drag's weight partial, the Hamiltonian), the verdicts and error paths
(status names, exit codes, the weather's fixed point and refusals, the config's ceiling and
battery checks, the arrival window), the readers and geography (the great circle's course,
the weather grid's edges and geopotential, units of wind and geopotential height, OSM and
GeoJSON buildings, the config files' messages), the sweeps and reports (vertiport pairs,
ranges, BOM'd CSV files, the checkpoint's resume, the results' columns, case ids, the route's
GeoJSON, the summary) and the planners (clearance, blocking heights, RRT*'s goal and steer, a
uniform wind's components).

The mechanism is the earlier audits' (bench/mutants.py): each mutant is a one-line change
of the package, planted alone, the covering tests run (``pytest -x -q -rfE -p no:randomly``,
600 s at most), the change reverted with ``git checkout`` before the next. Results go to
``mutation-audit-round3e.jsonl``.

    python bench/mutation_audit_round3e.py          # all mutants
    python bench/mutation_audit_round3e.py 3 10     # some of them, by number

The mutants were written from the package code and the user docs alone, before any test file
was read (no test was opened, listed or searched), and committed as they are. The covering
tests of each mutant are whole test directories by area (``tests/cruise``, ``tests/flight``,
``tests/weather``, ..., and ``tests/test_*.py`` for the top-level modules), the ones a
maintainer would run for the file mutated, not files chosen by their contents. It refuses to
start when the package has uncommitted changes (they would be reverted).
"""

from mutants import run_audit  # bench/mutants.py (the script's own folder)

# the Ctrl-C test is a timing test (it failed on the clean package on a busy machine)
SWEEP = "tests/sweep --deselect tests/sweep/test_faults.py::test_ctrl_c_stops_within_seconds_and_says_what_was_kept"
T_CORE = "tests/cruise tests/flight tests/cli"
T_FLIGHT = "tests/flight tests/cli tests/weather"
T_WEATHER = "tests/weather tests/cli"
T_CONFIG = "tests/config tests/cli"
T_GEO = "tests/geo tests/planning tests/cli"
T_REPORTS = "tests/reports tests/cli"
T_PLAN = "tests/planning tests/cli"

C = "docopt_cli/cruise/"
F = "docopt_cli/flight/"
W = "docopt_cli/weather/"
M = [
    # -- physics and numerics ------------------------------------------------------------------
    ("battery: the charge capacity from an energy by the full voltage, not the mean V_oc", "docopt_cli/battery.py",
     "    return energy / open_circuit_voltage.mean()",
     "    return energy / open_circuit_voltage.values[-1]", T_CORE),
    ("Woehler wear: the slope in the depth without the exponent", "docopt_cli/cost.py",
     "    return wear, exponent * wear / depth",
     "    return wear, wear / depth", "tests/cruise tests/flight tests/test_*.py"),
    ("holding reserve flown at the holding height above sea level, not above the destination", F + "reserve.py",
     "    altitude = destination_elevation + reserve.holding_altitude if holding else cruise_altitude",
     "    altitude = reserve.holding_altitude if holding else cruise_altitude", T_FLIGHT),
    ("faa-ifr reserve: 30 minutes for 14 CFR 91.167's 45", F + "reserve.py",
     '    "faa-ifr": (45.0, "cruise", "14 CFR 91.167(a)"),',
     '    "faa-ifr": (30.0, "cruise", "14 CFR 91.167(a)"),', T_FLIGHT),
    ("reserve flight's current P / V_oc, ignoring the pack's resistance", F + "reserve.py",
     "        return (2.0 * p / (voc + math.sqrt(disc)) if p > 0 else 0.0), voc",
     "        return (p / voc if p > 0 else 0.0), voc", T_FLIGHT),
    ("landing charge needed: the reserve's charge without the floor it ends at", F + "mission.py",
     "        return (flight.start_charge + reserve.contingency * trip_q,",
     "        return (flight.charge + reserve.contingency * trip_q,", T_FLIGHT),
    ("Woehler depth counted from the cruise's start charge, not the whole flight's first", "docopt_cli/model.py",
     "        return self.initial_charge if self.depth_from is None else self.depth_from",
     "        return self.initial_charge", "tests/cruise tests/flight tests/cli"),
    ("speed of sound: ISA's at the altitude over the weather file's given one", "docopt_cli/model.py",
     "        if self.speed_of_sound is not None:",
     "        if self.speed_of_sound is not None and self.altitude is None:", "tests/cruise tests/weather tests/cli"),
    ("general cruise: terminal voltage V_oc + I R (sign)", C + "general.py",
     "        terminal[i] = pt.voc - pt.r * cur",
     "        terminal[i] = pt.voc + pt.r * cur", T_CORE),
    ("general cruise: battery power bound without the electrical efficiency", C + "general.py",
     "                pb, dpb, name = m.eta * p_lim / m.beta, m.eta * dp_lim / m.beta, lim_name",
     "                pb, dpb, name = p_lim / m.beta, dp_lim / m.beta, lim_name", T_CORE),
    ("general cruise: the Woehler cost's slope in the final charge with the wrong sign", C + "general.py",
     "    return wear, -slope / cap",
     "    return wear, slope / cap", T_CORE),
    ("Hamiltonian: + J_W f for - J_W f", C + "costate.py",
     "    return rt + re + rf + position_costate * airspeed - costate * f",
     "    return rt + re + rf + position_costate * airspeed + costate * f", "tests/cruise tests/test_*.py"),
    ("Korn drag: d(M - Mcrit)/dW with the wrong sign", "docopt_cli/aerodynamics.py",
     "        dx_dw = cl / (c3 * weight)",
     "        dx_dw = -cl / (c3 * weight)", "tests/cruise tests/test_*.py"),
    # -- verdicts and error paths ----------------------------------------------------------------
    ("the take-off hover's short battery said as phase_infeasible, not battery_depleted", C + "solution.py",
     '    "hover_battery_short": (Status.BATTERY_DEPLETED,',
     '    "hover_battery_short": (Status.PHASE_INFEASIBLE,', "tests/flight tests/cli"),
    ("API: an electrical efficiency of exactly 1 refused", "docopt_cli/checks.py",
     '    number(a.electrical_efficiency, f"{name}.electrical_efficiency", gt=0, le=1)',
     '    number(a.electrical_efficiency, f"{name}.electrical_efficiency", gt=0, lt=1)', "tests/test_*.py tests/cruise tests/planning"),
    ("a city too large for planner.memory_limit exits 2, not 3", "docopt_cli/cli/app.py",
     "        _fail(str(exc), EXIT_INFEASIBLE)",
     "        _fail(str(exc), EXIT_INVALID)", "tests/cli tests/geo"),
    ("plan: 'no route' and 'infeasible mission' swapped in the error line", "docopt_cli/cli/app.py",
     '            what = "no route" if exc.status == "no_path" else "infeasible mission"',
     '            what = "infeasible mission" if exc.status == "no_path" else "no route"', "tests/cli tests/planning"),
    ("sweep: exit 1 counted on the invalid cases, not those with an internal error", "docopt_cli/cli/sweep_cmd.py",
     '        errors = result.counts.get("error", 0)',
     '        errors = result.counts.get("invalid", 0)', SWEEP + " tests/cli"),
    ("weather level cruise: 'did not settle' decided by the solution's success, not the fixed point's", W + "run.py",
     "    if not result.success and result.solution.has_profile:  # the times did not settle",
     "    if not result.solution.success and result.solution.has_profile:  # the times did not settle", T_WEATHER),
    ("weather fixed point: stops only when the air is the same AND the times settled", W + "route.py",
     "        if _same_air(new_air, air) or change <= tolerance:",
     "        if _same_air(new_air, air) and change <= tolerance:", T_WEATHER),
    ("weather: a departure outside the file's times refused even with hold_edges", W + "config.py",
     "            if not grid.time[0] <= t <= grid.time[-1] and not self.hold_edges:",
     "            if not grid.time[0] <= t <= grid.time[-1]:", T_WEATHER + " tests/config"),
    ("weather: mission.air_density refused with the file's wind instead of its temperature", W + "config.py",
     '    if m.air_density is not None and "t" in source.names:',
     '    if m.air_density is not None and "u" in source.names:', T_WEATHER + " tests/config"),
    ("ceiling: a list of candidates refused when any one (not every one) is above it", "docopt_cli/config/solve.py",
     "        if heights and min(heights) > ceiling:",
     "        if heights and max(heights) > ceiling:", T_CONFIG + " tests/flight"),
    ("min_battery_voltage checked against the empty battery's voltage, not the full one's", "docopt_cli/config/solve.py",
     "                self.min_battery_voltage >= self.open_circuit_voltage().values[-1]:",
     "                self.min_battery_voltage >= self.open_circuit_voltage().values[0]:", T_CONFIG),
    ("a fuel reserve no longer makes a case constrained (the sweep batches it unconstrained)", "docopt_cli/config/solve.py",
     "            m.fuel_reserve > 0",
     "            m.fuel_reserve < 0", T_CONFIG + " " + SWEEP),
    ("arrival window: the flight aims at the far end of the window", F + "mission.py",
     "        target = lo if t_free < lo else hi",
     "        target = hi if t_free < lo else lo", T_FLIGHT),
    # -- readers and geography -------------------------------------------------------------------
    ("great circle: the back azimuth taken as the course (headwinds read as tailwinds)", W + "route.py",
     "        course = np.radians(np.mod(np.asarray(back) + 180.0, 360.0))",
     "        course = np.radians(np.mod(np.asarray(back), 360.0))", T_WEATHER),
    ("profile.csv's lon in [0, 360) instead of [-180, 180)", W + "run.py",
     '    return {"lon": ((lon + 180.0) % 360.0) - 180.0, "lat": lat,',
     '    return {"lon": lon % 360.0, "lat": lat,', T_WEATHER),
    ("weather grid, hold_edges: a longitude past the east edge held at the west one", W + "grid.py",
     "                x = np.where(beyond, np.where(to_east_edge <= to_west_edge, grid[-1], lo), x)",
     "                x = np.where(beyond, np.where(to_east_edge <= to_west_edge, lo, grid[-1]), x)", T_WEATHER),
    ("weather grid: the altitude's geopotential from the geometric altitude (no R z / (R + z))", W + "grid.py",
     "        target = STANDARD_GRAVITY * np.asarray(geopotential_altitude(h))",
     "        target = STANDARD_GRAVITY * h", T_WEATHER),
    ("weather file: wind in knots converted by the inverse factor", W + "read.py",
     '"knots": 1852.0 / 3600.0,',
     '"knots": 3600.0 / 1852.0,', T_WEATHER),
    ("weather file: a geopotential height without units read as geopotential (no g0)", W + "read.py",
     '        return values * (STANDARD_GRAVITY if role == "gh" else 1.0)',
     "        return values", T_WEATHER),
    ("OSM: a triangular building (4 positions) dropped", "docopt_cli/geo/osm.py",
     "                if len(ring) >= 4 and np.isfinite(ring).all():",
     "                if len(ring) > 4 and np.isfinite(ring).all():", T_GEO),
    ("footprints: the height read from 'height' whatever height_property says", "docopt_cli/geo/load.py",
     "            h = parse_height(props.get(height_property))",
     '            h = parse_height(props.get("height"))', T_GEO),
    ("a section read from its own file reported as from the main config", "docopt_cli/config/files.py",
     "        sources[name] = str(ref)",
     "        sources[name] = str(path)", T_CONFIG),
    ("duplicate key: the first occurrence's line number off by one", "docopt_cli/config/files.py",
     "(first at line {seen[key] + 1})",
     "(first at line {seen[key]})", T_CONFIG),
    # -- sweeps and reports --------------------------------------------------------------------
    ("routes: pairs: all flies each pair one way only", "docopt_cli/sweep/spec.py",
     "        pairs = [(a, b) for a in points for b in points if a != b]",
     "        pairs = [(a, b) for a in points for b in points if a < b]", SWEEP),
    ("vary ranges: stop left out (endpoint=False)", "docopt_cli/sweep/spec.py",
     "        xs = [float(x) for x in np.linspace(a, b, self.num)]",
     "        xs = [float(x) for x in np.linspace(a, b, self.num, endpoint=False)]", SWEEP),
    ("sweep CSV files: a byte-order mark kept in the first column's name", "docopt_cli/sweep/spec.py",
     '        text = data.decode("utf-8-sig")',
     '        text = data.decode("utf-8")', SWEEP),
    ("resume: the empty piece after the last newline checked as a row (one line dropped)", "docopt_cli/sweep/checkpoint.py",
     "        for line in lines[1:-1]:  # the last piece has no newline: empty, or a torn line",
     "        for line in lines[1:]:  # the last piece has no newline: empty, or a torn line", SWEEP),
    ("results.csv: the status columns before the inputs", "docopt_cli/sweep/table.py",
     "    head = [n for n in LEADING if n in seen] + inputs + [n for n in STATUS if n in seen]",
     "    head = [n for n in LEADING if n in seen] + [n for n in STATUS if n in seen] + inputs", SWEEP),
    ("case id: the content of the files a case reads left out of its hash", "docopt_cli/sweep/cases.py",
     "    return hashlib.sha256((extra + text).encode()).hexdigest()[:16]",
     "    return hashlib.sha256(text.encode()).hexdigest()[:16]", SWEEP),
    ("path.geojson: coordinates as (lat, lon)", "docopt_cli/reports/formats.py",
     "                                     for a, b in zip(lon, lat)]}}]}",
     "                                     for a, b in zip(lat, lon)]}}]}", T_REPORTS + " tests/geo"),
    ("summary: min_airspeed_mps over every sample (a whole flight's hover's 0 m/s)", "docopt_cli/reports/summary.py",
     '            "min_airspeed_mps": float(airspeed.min()),',
     '            "min_airspeed_mps": float(solution.airspeed.min()),', T_REPORTS + " tests/flight"),
    # -- planning ----------------------------------------------------------------------------------
    ("cylinders: the clearance not added to the blocking radii", "docopt_cli/planning/cities.py",
     "    radii = city.radius[mask].astype(float) + clearance",
     "    radii = city.radius[mask].astype(float)", T_PLAN),
    ("cylinders: one exactly as tall as the altitude does not block", "docopt_cli/planning/cities.py",
     "    mask = city.height >= altitude",
     "    mask = city.height > altitude", T_PLAN),
    ("RRT*: the dearest goal link kept, not the cheapest", "docopt_cli/planning/sampling/rrt.py",
     "    k = int(np.argmin(tot))",
     "    k = int(np.argmax(tot))", T_PLAN),
    ("RRT*: the default steer the longer of a tenth of the diagonal and twice the free path", "docopt_cli/planning/sampling/rrt.py",
     "    return min(diag / 10.0, 2.0 * free_path)",
     "    return max(diag / 10.0, 2.0 * free_path)", T_PLAN),
    ("uniform wind over a city: sin and cos of the course swapped in the along-track part", "docopt_cli/model.py",
     "        along = self.east * np.sin(course) + self.north * np.cos(course)",
     "        along = self.east * np.cos(course) + self.north * np.sin(course)", T_PLAN + " tests/test_*.py"),
]

if __name__ == "__main__":
    run_audit(M, "mutation-audit-round3e.jsonl")
