# ruff: noqa: E501  (the mutants are one line each, as they are planted)
"""The hand-planted mutation audit of docs/mutation-audit.md: each mutant is a one-line change of
the package, planted alone, the tests that cover its module run (``pytest -x``), the change
reverted with ``git checkout`` before the next. Results go to ``mutation-audit.jsonl`` (one
JSON row a mutant: file:line, caught or not, the first failing test).

    python bench/mutation_audit.py          # all mutants (about 15 minutes on 2 busy cores)
    python bench/mutation_audit.py 3 10     # some of them, by number

It refuses to start when the package has uncommitted changes (they would be reverted).
"""

from mutants import run_audit  # bench/mutants.py (the script's own folder)

T_EXACT = "tests/planning/exact/test_gap_exact.py tests/planning/exact/test_disks.py tests/planning/obstacles/test_disks.py"
T_UNITS = "tests/config/test_gap_units.py tests/config/test_quantities.py"
T_GEO = "tests/geo/test_gap_geo.py tests/geo/test_projection.py tests/geo/test_features.py tests/geo/test_city_cache.py"
T_REP = "tests/reports/test_gap_reports.py tests/reports/test_reports.py"
T_POLY = "tests/planning/test_gap_polygons.py tests/planning/obstacles/test_polygons.py tests/planning/exact/test_polygons_wind.py"
T_ROAD = "tests/planning/test_gap_polygons.py tests/planning/sampling/test_roadmap.py"
T_SWEEP = "tests/sweep/test_gap_retries.py tests/sweep/test_run.py"
M = [
 ("visibility.py disk bound", "docopt_cli/planning/exact/disks.py", "                      - 2.0 * city.radii)", "                      - 1.0 * city.radii)", T_EXACT),
 ("visibility.py segment bound min->max", "docopt_cli/planning/exact/disks.py", "keep = np.nonzero(np.minimum(via_p, via_q) <= self.bound", "keep = np.nonzero(np.maximum(via_p, via_q) <= self.bound", T_EXACT),
 ("visibility.py pair bound 2(ri+rj)->(ri+rj)", "docopt_cli/planning/exact/disks.py", "+ r_g[k0:k1, None]) - 2.0 * (rr[k0:k1, None] + cr[None, :])", "+ r_g[k0:k1, None]) - (rr[k0:k1, None] + cr[None, :])", T_EXACT),
 ("visibility.py A* heuristic to start", "docopt_cli/planning/exact/disks.py", "h = costs.unit * np.hypot(*(xy - self.g).T)", "h = costs.unit * np.hypot(*(xy - self.s).T)", T_EXACT),
 ("visibility.py widening x4 -> x1", "docopt_cli/planning/exact/disks.py", "cost_bound = base + 4.0 * max(cost_bound - base, 1e-9 * base)", "cost_bound = base + 1.5 * max(cost_bound - base, 1e-9 * base)", T_EXACT),
 ("visibility.py on-circle tol dropped +1e-9", "docopt_cli/planning/exact/disks.py", "    tol = radii * GRAZE_TOLERANCE + 1e-9\n", "    tol = radii * GRAZE_TOLERANCE * 0.0\n", T_EXACT),
 ("geometry.py point tangents both +half", "docopt_cli/planning/obstacles/disks.py", "ang = np.concatenate([base[ids] + half[ids], base[ids] - half[ids]])", "ang = np.concatenate([base[ids] + half[ids], base[ids] + half[ids]])", T_EXACT),
 ("geometry.py inner bitangent aj without pi", "docopt_cli/planning/obstacles/disks.py", "        out_aj.append(a + math.pi)", "        out_aj.append(a)", T_EXACT),
 ("geometry.py inner tangents where outer exist", "docopt_cli/planning/obstacles/disks.py", "    ok = d > ri + rj + GAP_TOLERANCE\n", "    ok = d > np.abs(ri - rj) + GAP_TOLERANCE\n", T_EXACT),
 ("_tangent_numba.py arc cover cos_half sign", "docopt_cli/planning/exact/_tangent_numba.py", "cos_half = (rk * rk + d * d - rj * rj)", "cos_half = (rk * rk + d * d + rj * rj)", "tests/planning/exact/test_gap_exact.py tests/planning/exact/test_exact_kernel.py tests/planning/exact/test_tangent.py"),
 ("quantities.py power: ** -> *", "docopt_cli/config/quantities.py", "result = (factor ** int(value), tuple(d * int(value) for d in dims))", "result = (factor * int(value), tuple(d * int(value) for d in dims))", T_UNITS),
 ("quantities.py exponent limit on positive powers only", "docopt_cli/config/quantities.py", "if abs(int(value)) > MAX_EXPONENT:", "if int(value) > MAX_EXPONENT:", T_UNITS),
 ("quantities.py reciprocal keeps factor", "docopt_cli/config/quantities.py", "factor, dims = 1.0 / factor, tuple(-d for d in dims)", "factor, dims = factor, tuple(-d for d in dims)", T_UNITS),
 ("quantities.py division f2/factor", "docopt_cli/config/quantities.py", "factor = factor * f2 if sign > 0 else factor / f2", "factor = factor * f2 if sign > 0 else f2 / factor", T_UNITS),
 ("quantities.py pint factor dropped", "docopt_cli/config/quantities.py", "    return float(q.magnitude), tuple(dims)", "    return 1.0, tuple(dims)", T_UNITS),
 ("quantities.py lbf rounded", "docopt_cli/config/quantities.py", '"lbf": (4.4482216152605, _FORCE)', '"lbf": (4.448, _FORCE)', T_UNITS),
 ("quantities.py centi 1e-3", "docopt_cli/config/quantities.py", '"c": 1e-2,', '"c": 1e-3,', T_UNITS),
 ("quantities.py MAX_EXPONENT 5", "docopt_cli/config/quantities.py", "MAX_EXPONENT = 4\n", "MAX_EXPONENT = 5\n", T_UNITS),
 ("units.py km/h inverted", "docopt_cli/units.py", "KILOMETRE_PER_HOUR = KILOMETRE / HOUR", "KILOMETRE_PER_HOUR = HOUR / KILOMETRE", T_UNITS),
 ("heights.py OSM feet (60') dropped", "docopt_cli/geo/heights.py", "v = parse_number(value.strip()[:-1]) * _FOOT", "v = parse_number(value.strip()[:-1])", T_GEO),
 ("heights.py zero height refused", "docopt_cli/geo/heights.py", "    if v < 0:\n        raise Unreadable(f\"{str(value)[:30]!r} is negative\")", "    if v <= 0:\n        raise Unreadable(f\"{str(value)[:30]!r} is negative\")", T_GEO),
 ("build.py key without mtime", "docopt_cli/geo/build.py", "st.st_size, st.st_mtime_ns, st.st_ctime_ns,", "st.st_size, st.st_ctime_ns,", T_GEO),
 ("build.py key without zones", "docopt_cli/geo/build.py", "for spec in (c.buildings, c.osm, c.no_fly_zones):", "for spec in (c.buildings, c.osm):", T_GEO),
 ("projection.py longitude limit 90", "docopt_cli/geo/projection.py", "(np.abs(lon) <= 180)", "(np.abs(lon) <= 90)", T_GEO),
 ("projection.py inverse not always_xy", 'docopt_cli/geo/projection.py', 'self._inv = Transformer.from_crs(self.crs, "EPSG:4326", always_xy=True)', 'self._inv = Transformer.from_crs(self.crs, "EPSG:4326", always_xy=False)', T_GEO),
 ("reports.py summary.json not last", "docopt_cli/reports/folder.py", 'order = sorted(self._temps, key=lambda pair: pair[1].name == "summary.json")', "order = list(self._temps)", T_REP),
 ("reports.py shared lock", "docopt_cli/reports/folder.py", "fcntl.flock(fd, fcntl.LOCK_EX)", "fcntl.flock(fd, fcntl.LOCK_SH)", T_REP),
 ("reports.py fuel shadow price / g", "docopt_cli/reports/summary.py", "solution.fuel_shadow_price * m.gravity", "solution.fuel_shadow_price / m.gravity", T_REP + " tests/cli/test_render.py"),
 ("reports.py fuel DOC first point", "docopt_cli/reports/summary.py", '"doc_fuel_usd": float(solution.doc_fuel[-1]),', '"doc_fuel_usd": float(solution.doc_fuel[0]),', T_REP),
 ("polygons.py end-on-edge inward sign", "docopt_cli/planning/obstacles/polygons.py", "& (s_q < 1 - eps_e) & (-inward > eta)", "& (s_q < 1 - eps_e) & (inward > eta)", T_POLY),
 ("polygons.py start-on-edge test dropped", "docopt_cli/planning/obstacles/polygons.py", "    return proper | vertex | p_in | q_in", "    return proper | vertex | q_in", T_POLY),
 ("polygons.py convexity test flipped", "docopt_cli/planning/obstacles/polygons.py", "convex = _cross(e2x, e2y, e1x, e1y) >= 0", "convex = _cross(e2x, e2y, e1x, e1y) <= 0", T_POLY),
 ("roadmap.py knn drops last neighbour", "docopt_cli/planning/sampling/roadmap.py", "near[:, 1:].ravel()", "near[:, :-1].ravel()", T_ROAD),
 ("roadmap.py knn queries k not k+1", "docopt_cli/planning/sampling/roadmap.py", "_, near = cKDTree(points).query(points, k + 1)", "_, near = cKDTree(points).query(points, k + 1)\n    near = near[:, :k]", T_ROAD),
 ("roadmap.py unique edges not deduped", "docopt_cli/planning/sampling/roadmap.py", "key = key[np.concatenate([[True], key[1:] != key[:-1]])]", "key = key[np.concatenate([[True], key[1:] >= key[:-1]])]", T_ROAD),
 ("roadmap.py NEIGHBOURS 12", "docopt_cli/planning/sampling/roadmap.py", "NEIGHBOURS = 16\n", "NEIGHBOURS = 12\n", T_ROAD),
 ("execute.py attempt <=", "docopt_cli/sweep/execute.py", "    if attempt < MAX_ATTEMPTS:", "    if attempt <= MAX_ATTEMPTS:", T_SWEEP),
 ("execute.py cases start at attempt 2", "docopt_cli/sweep/execute.py", "queue.extend(([case], 1) for case in task)", "queue.extend(([case], 2) for case in task)", T_SWEEP),
 ("execute.py MAX_ATTEMPTS 2", "docopt_cli/sweep/execute.py", "MAX_ATTEMPTS = 3\n", "MAX_ATTEMPTS = 2\n", T_SWEEP),
 ("execute.py broken pool not renewed", "docopt_cli/sweep/execute.py", "                running.clear()\n                pool.renew()", "                running.clear()", T_SWEEP),
]



def main():
    run_audit(M, "mutation-audit.jsonl")


if __name__ == "__main__":
    main()
