# ruff: noqa: E501  (the mutants are one line each, as they are planted)
"""The third round's mutation audit (docs/mutation-audit.md, "Round three audit"): the code of
the whole flight (flight/), its config (config/flight.py, the flight fields of config/solve.py,
Duration and Altitude in config/quantities.py), its reports (reports/summary.py, cli/reports.py before issue 27 moved it) and the readers
hardened in the same round (config/netcdf.py, config/files.py, geo/).

The mechanism is bench/mutation_audit.py's: each mutant is a one-line change of the package,
planted alone, the test files that import its module run (``pytest -x -q -p no:randomly``,
600 s at most), the change reverted with ``git checkout`` before the next. Results go to
``mutation-audit-round3.jsonl`` (one JSON row a mutant: file:line, caught or not, the first
failing test; ``hang`` where the timeout ended the run, which is counted as caught only if the
suite itself fails on it: see the docs).

    python bench/mutation_audit_round3.py          # all mutants (about an hour on 2 busy cores)
    python bench/mutation_audit_round3.py 3 10     # some of them, by number
    python bench/mutation_audit_round3.py --new 3  # with the round's new audit tests only

The mutants were written from the code and the docs alone, before any test file was read.
It refuses to start when the package has uncommitted changes (they would be reverted).
"""

from mutants import run_audit  # bench/mutants.py (the script's own folder)

# the test files that import each module (chosen by their import lines, not their bodies)
T_FLIGHT = "tests/flight/test_whole.py tests/flight/test_against_reference.py tests/cli/test_whole_flight_cli.py"
T_QUANT = "tests/config/test_quantities.py tests/config/test_gap_units.py tests/config/test_models.py tests/cli/test_whole_flight_cli.py"
T_CONFIG = "tests/config/test_models.py tests/config/test_plan_config.py tests/cli/test_bad_configs.py tests/cli/test_likely_mistakes.py tests/cli/test_whole_flight_cli.py"
T_REP = "tests/reports/test_reports.py tests/reports/test_gap_reports.py tests/cli/test_render.py tests/cli/test_whole_flight_cli.py"
T_NETCDF = "tests/config/test_wind_field_netcdf.py tests/cli/test_hostile_readers.py tests/cli/test_reader_properties.py"
T_FILES = "tests/cli/test_hostile.py tests/cli/test_bad_configs.py tests/config/test_models.py"
T_GEO = "tests/geo/test_features.py tests/geo/test_projection.py tests/geo/test_osm.py tests/geo/test_gap_geo.py tests/geo/test_city_cache.py tests/cli/test_hostile_readers.py tests/cli/test_reader_properties.py"
#: the round's audit tests, one file a package folder (run alone with --new)
NEW = {"flight": "tests/flight/test_audit_round3.py", "config": "tests/config/test_audit_round3.py",
       "cli": "tests/cli/test_audit_round3.py", "geo": "tests/geo/test_audit_round3.py"}
M = [
 ('vertical.py hover power: factor 2 dropped from sqrt(2 rho A)', 'docopt_cli/flight/vertical.py', 'np.sqrt(2.0 * air_density * disk_area))', 'np.sqrt(air_density * disk_area))', T_FLIGHT),
 ('vertical.py hover rise power replaces the hover power (= for +=)', 'docopt_cli/flight/vertical.py', '        power += weight * rise / duration', '        power = weight * rise / duration', T_FLIGHT),
 ('vertical.py hover battery power times efficiency', 'docopt_cli/flight/vertical.py', 'p_e = ac.hybridization * power / ac.electrical_efficiency', 'p_e = ac.hybridization * power * ac.electrical_efficiency', T_FLIGHT),
 ('vertical.py coulomb price: + J_Q', 'docopt_cli/flight/vertical.py', 'self.mu = (costs.electricity + costs.battery_wear) * self.voc - prices.charge', 'self.mu = (costs.electricity + costs.battery_wear) * self.voc + prices.charge', T_FLIGHT),
 ('vertical.py climb power bound drops the induced drag', 'docopt_cli/flight/vertical.py', 'c = self.pb / v - d0 - k - wave', 'c = self.pb / v - d0 - wave', T_FLIGHT),
 ('vertical.py descent thrust floor dropped (regenerates)', 'docopt_cli/flight/vertical.py', 't = d + self.w * sin if self.climb else np.maximum(d - self.w * sin, 0.0)', 't = d + self.w * sin if self.climb else (d - self.w * sin)', T_FLIGHT),
 ('vertical.py ground metre price sign', 'docopt_cli/flight/vertical.py', 'phi = np.where(ok, (n - self.metre * vg) / vz, math.inf)', 'phi = np.where(ok, (n + self.metre * vg) / vz, math.inf)', T_FLIGHT),
 ('vertical.py verdict at the take-off state (first blocked pass)', 'docopt_cli/flight/vertical.py', 'if bad.size and (same or k == blocked):', 'if bad.size:', T_FLIGHT),
 ("vertical.py verdict altitude: the layer's top edge", 'docopt_cli/flight/vertical.py', 'raise PhaseInfeasible(name, float(edges[k]), _why(layers, climb, k))', 'raise PhaseInfeasible(name, float(edges[k + 1]), _why(layers, climb, k))', T_FLIGHT),
 ("vertical.py _why: the climb's message for a descent", 'docopt_cli/flight/vertical.py', '    rate = f"{layers.min_rate:.3g} m/s"\n    if climb:', '    rate = f"{layers.min_rate:.3g} m/s"\n    if not climb:', T_FLIGHT),
 ('vertical.py layers: min for max (at most 8)', 'docopt_cli/flight/vertical.py', 'count = max(MIN_LAYERS, math.ceil(span / MAX_LAYER))', 'count = min(MIN_LAYERS, math.ceil(span / MAX_LAYER))', T_FLIGHT),
 ('whole.py metre price per airspeed, not ground speed', 'docopt_cli/flight/whole.py', 'return Prices(jw, jq, n / float(sol.ground_speed[k]))', 'return Prices(jw, jq, n / float(sol.airspeed[k]))', T_FLIGHT),
 ('whole.py hover verdict: charge below 0, not below the reserve', 'docopt_cli/flight/whole.py', '    if q1 < m.reserve_charge:', '    if q1 < 0.0:', T_FLIGHT),
 ('whole.py cruise reserve drops the descent and landing charge', 'docopt_cli/flight/whole.py', '        reserve = m.reserve_charge + need_q', '        reserve = m.reserve_charge', T_FLIGHT),
 ('whole.py battery-short verdict against the take-off charge', 'docopt_cli/flight/whole.py', '        if reserve > q2:', '        if reserve > q1:', T_FLIGHT),
 ('whole.py unsettled verdict inverted (answer returned)', 'docopt_cli/flight/whole.py', '    else:  # never settled: no verdict rather than a wrong one\n        if sol.has_profile:', '    else:  # never settled: no verdict rather than a wrong one\n        if not sol.has_profile:', T_FLIGHT),
 ('whole.py choose_altitude keeps the dearest', 'docopt_cli/flight/whole.py', 'if sol.success and (best is None or sol.doc_usd < best.doc_usd):', 'if sol.success and (best is None or sol.doc_usd > best.doc_usd):', T_FLIGHT),
 ('whole.py phase energy_kwh / 3.6e3', 'docopt_cli/flight/whole.py', '"energy_kwh": float(energy) / 3.6e6', '"energy_kwh": float(energy) / 3.6e3', T_FLIGHT),
 ('whole.py destination without the hover height', 'docopt_cli/flight/whole.py', 'h_a, h_b = plan.departure_elevation + rise, plan.destination_elevation + rise', 'h_a, h_b = plan.departure_elevation + rise, plan.destination_elevation', T_FLIGHT),
 ('reserve.py faa-vfr-night 30 min', 'docopt_cli/flight/reserve.py', '"faa-vfr-night": (45.0,', '"faa-vfr-night": (30.0,', T_FLIGHT),
 ('reserve.py custom minutes taken as minutes (x60)', 'docopt_cli/flight/reserve.py', 'return cls(rule, float(minutes), str(speed),', 'return cls(rule, float(minutes) * 60.0, str(speed),', T_FLIGHT),
 ('reserve.py holding altitude without the destination elevation', 'docopt_cli/flight/reserve.py', 'altitude = destination_elevation + reserve.holding_altitude if holding else cruise_altitude', 'altitude = reserve.holding_altitude if holding else cruise_altitude', T_FLIGHT),
 ('reserve.py alternate leg dropped from the duration', 'docopt_cli/flight/reserve.py', 'duration = reserve.minutes + reserve.alternate / v0', 'duration = reserve.minutes', T_FLIGHT),
 ('reserve.py golden section keeps the larger power', 'docopt_cli/flight/reserve.py', '        if power(c) < power(d):', '        if power(c) > power(d):', T_FLIGHT),
 ('mission.py repriced phases: price sign', 'docopt_cli/flight/mission.py', 'p["doc_usd"] + (time_cost - price) * p["time_s"]', 'p["doc_usd"] + (price - time_cost) * p["time_s"]', T_FLIGHT),
 ('mission.py window: the wrong end aimed at', 'docopt_cli/flight/mission.py', 'target = lo if t_free < lo else hi', 'target = hi if t_free < lo else lo', T_FLIGHT),
 ('mission.py arrival verdict: too slow inverted', 'docopt_cli/flight/mission.py', 'if not sa.success or sa.flight_time < target - ARRIVAL_TOL:', 'if not sa.success or sa.flight_time > target - ARRIVAL_TOL:', T_FLIGHT),
 ('mission.py implied time price / HOUR', 'docopt_cli/flight/mission.py', '"implied_time_cost_usd_per_h": price * HOUR', '"implied_time_cost_usd_per_h": price / HOUR', T_FLIGHT),
 ('roots.py Illinois keeps the wrong end', 'docopt_cli/flight/roots.py', 'if (fc > 0) == (fb > 0):', 'if (fc > 0) == (fa > 0):', T_FLIGHT),
 ('quantities.py flight level x 0.3048', 'docopt_cli/config/quantities.py', 'return int(level.group(1)) * 30.48', 'return int(level.group(1)) * 0.3048', T_QUANT),
 ('quantities.py clock hours x 360', 'docopt_cli/config/quantities.py', 'return int(h) * 3600.0 + int(mnt) * 60.0 + int(sec or 0)', 'return int(h) * 360.0 + int(mnt) * 60.0 + int(sec or 0)', T_QUANT),
 ('quantities.py duration parts need three', 'docopt_cli/config/quantities.py', 'whole = len(parts) > 1 and ends[-1] == len(text) and all(', 'whole = len(parts) > 2 and ends[-1] == len(text) and all(', T_QUANT),
 ('flight.py candidates: count without +1', 'docopt_cli/config/flight.py', 'n = math.floor((high - low) / self.step * (1 + 1e-12)) + 1', 'n = math.floor((high - low) / self.step * (1 + 1e-12))', T_CONFIG),
 ('flight.py arrival window after == before allowed', 'docopt_cli/config/flight.py', 'not self.after < self.before:', 'not self.after <= self.before:', T_CONFIG),
 ('flight.py altitude floor: min of the ends', 'docopt_cli/config/flight.py', 'floor = max(mission.departure_elevation, mission.destination_elevation) + rise', 'floor = min(mission.departure_elevation, mission.destination_elevation) + rise', T_CONFIG),
 ('flight.py min_vertical_rate default 500 ft/s', 'docopt_cli/config/flight.py', 'Field(500 * 0.3048 / 60, gt=0, le=50', 'Field(500 * 0.3048, gt=0, le=50', T_CONFIG),
 ('solve.py Hover takeoff and landing swapped', 'docopt_cli/config/solve.py', 'hover = None if m.hover is None else Hover(m.hover.takeoff, m.hover.landing,', 'hover = None if m.hover is None else Hover(m.hover.landing, m.hover.takeoff,', T_CONFIG),
 ('reports.py edge warning: highest/lowest by min', 'docopt_cli/reports/summary.py', 'edge = "highest" if solution.cruise_altitude == max(feasible) else "lowest"', 'edge = "highest" if solution.cruise_altitude == min(feasible) else "lowest"', T_REP),
 ('reports.py no-verdict warning on phase_infeasible', 'docopt_cli/reports/summary.py', 'if a["status"] == "shooting_failed"]', 'if a["status"] == "phase_infeasible"]', T_REP),
 ('reports.py reserve block guarded by the arrival', 'docopt_cli/reports/summary.py', '    if getattr(solution, "reserve", None):', '    if getattr(solution, "arrival", None):', T_REP),
 ('reports.py hover samples counted as flying', 'docopt_cli/reports/summary.py', 'flying = solution.airspeed > 0', 'flying = solution.airspeed >= 0', T_REP),
 ('netcdf.py CDF-2 begin read as 32-bit', 'docopt_cli/config/netcdf.py', 'r.take(4 if version == 1 else 8)  # begin', 'r.take(4 if version != 5 else 8)  # begin', T_NETCDF),
 ('netcdf.py name padding n % 4', 'docopt_cli/config/netcdf.py', '        self.take(-n % 4)', '        self.take(n % 4)', T_NETCDF),
 ('netcdf.py double of 4 bytes', 'docopt_cli/config/netcdf.py', '6: ("double", 8, True)', '6: ("double", 4, True)', T_NETCDF),
 ('netcdf.py count bound in items, not bytes', 'docopt_cli/config/netcdf.py', 'if n < 0 or n * each > len(self.data) - self.pos:', 'if n < 0 or n > len(self.data) - self.pos:', T_NETCDF),
 ('files.py read stops at the limit (never too large)', 'docopt_cli/config/files.py', '        while size <= limit:', '        while size < limit:', T_FILES),
 ("files.py duplicate key's first line off by one", 'docopt_cli/config/files.py', '(first at line {seen[key] + 1})', '(first at line {seen[key]})', T_FILES),
 ("heights.py feet (') not converted", 'docopt_cli/geo/heights.py', 'v = parse_number(value.strip()[:-1]) * _FOOT', 'v = parse_number(value.strip()[:-1])', T_GEO),
 ('heights.py zero levels refused', 'docopt_cli/geo/heights.py', 'if not 0 <= v <= MAX_LEVELS:', 'if not 0 < v <= MAX_LEVELS:', T_GEO),
 ('load.py default-height note counts the unreadable too', 'docopt_cli/geo/load.py', 'used = int((source == 2).sum()) - sum(1 for k in warned if source[k] == 2)', 'used = int((source == 2).sum())', T_GEO),
 ('osm.py multipolygon member ways counted as lost', 'docopt_cli/geo/osm.py', 'lost = [fid for fid in expected if fid not in made and fid not in members]', 'lost = [fid for fid in expected if fid not in made]', T_GEO),
 ('osm.py positions counted per ring', 'docopt_cli/geo/osm.py', '                positions += len(ring)', '                positions = len(ring)', T_GEO),
 ('projection.py CRS transform check dropped', 'docopt_cli/geo/projection.py', '        Transformer.from_crs(crs, "EPSG:4326", always_xy=True)\n    except (CRSError, ProjError) as exc:\n        raise GeoError(f"CRS', '        pass\n    except (CRSError, ProjError) as exc:\n        raise GeoError(f"CRS', T_GEO),
]


def _new_tests(path: str) -> str:
    """The round's audit test file of the module's package folder."""
    part = path.split("/")[1]
    folder = {"flight": "flight", "config": "config", "cli": "cli", "geo": "geo"}[part]
    return NEW[folder]



def main():
    run_audit(M, "mutation-audit-round3.jsonl", new_tests=_new_tests)


if __name__ == "__main__":
    main()
