"""The compiled A* over the lazily generated tangent graph (docopt_cli/planning/_tangent_numba.py)
against the package's exact planner :func:`visibility_path` (the oracle: a relaxation solved by
scipy's Dijkstra, no code in common with the kernel) on many small cities; every path checked
here by code of its own (segments, tangency, senses and arcs from the disks alone; the sampled
waypoints by the brute-force penetration of tests/brute_planning.py and by shapely); the
departures the kernel generates for a circle against a brute-force list of all free tangent
segments (what its pruning must not lose); and the 16k city's length. Skipped without numba.
"""

from __future__ import annotations

import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

shapely = pytest.importorskip("shapely")

from docopt_cli.planning.cities import blocking_disks, random_city  # noqa: E402
from docopt_cli.planning.exact import _tangent_numba as compiled  # noqa: E402
from docopt_cli.planning.exact import tangent, visibility_path  # noqa: E402
from docopt_cli.planning.obstacles.disks import Disks  # noqa: E402
from tests.brute_planning import path_penetration  # noqa: E402
from tests.planning.common import GOAL, START, disks, paper_city  # noqa: E402

pytestmark = pytest.mark.skipif(not compiled.AVAILABLE, reason="numba is not installed")


@pytest.fixture(autouse=True)
def _oracle_is_the_relaxation(monkeypatch):
    """The oracle must stay independent: should visibility_path be able to hand large cities
    to this kernel, keep it on its own relaxation."""
    from docopt_cli.planning import exact

    monkeypatch.setattr(exact, "EXACT_KERNEL", "relaxation", raising=False)

ROOT = Path(__file__).resolve().parents[3]
TWO_PI = 2.0 * math.pi
GAP = 1e-6  # the passage between disks closer than this is closed (the spec)


# --------------------------------------------------------------------------- independent checks


def _lim(r):
    """A segment is blocked by a disk whose centre comes closer than this (the spec)."""
    return np.asarray(r) * (1.0 - 1e-9) - 1e-9


def _seg_dist(c, a, b):
    """Distance from centres ``c`` (n, 2) to the segment ``a -> b``."""
    ab = b - a
    den = float(ab @ ab)
    t = np.zeros(len(c)) if den == 0 else np.clip((c - a) @ ab / den, 0.0, 1.0)
    return np.hypot(*(c - (a + t[:, None] * ab)).T)


def _sense_of(center, point, direction):
    """0 if moving along ``direction`` at ``point`` turns counter-clockwise about ``center``."""
    rad = point - center
    return 0 if rad[0] * direction[1] - rad[1] * direction[0] > 0 else 1


def check_path(res, s, g, d: Disks):
    """The kernel's exact path, checked from the disks alone: it runs from ``s`` to ``g``
    through tangent segments that enter no disk and arcs that no other disk covers (nor
    touches within the gap tolerance), the senses agree at both ends of every segment, and
    the lengths add up to the reported one."""
    c, r = d.centers, d.radii
    s, g = np.asarray(s, float), np.asarray(g, float)
    pts = [s]
    total = 0.0
    arcs = []
    for k, sense, a, b in zip(res.circles, res.senses, res.arrive, res.leave):
        p = c[k] + r[k] * np.array([math.cos(a), math.sin(a)])
        q = c[k] + r[k] * np.array([math.cos(b), math.sin(b)])
        width = (b - a) % TWO_PI if sense == 0 else (a - b) % TWO_PI
        arcs.append((k, sense, a, width))
        total += r[k] * width
        pts += [p, q]
    pts.append(g)
    scale = 1.0 + float(np.abs(np.concatenate([c.ravel(), s, g])).max())
    # Segments: start -> first arrival, leave -> next arrival, last leave -> goal.
    for m in range(0, len(pts), 2):
        a_, b_ = pts[m], pts[m + 1]
        total += math.hypot(*(b_ - a_))
        dist = _seg_dist(c, a_, b_)
        assert (dist - np.maximum(_lim(r), 0.0)).min() >= -1e-12 * scale, "a segment enters a disk"
        length = math.hypot(*(b_ - a_))
        if length < 1e-9 * scale:
            continue
        t = (b_ - a_) / length
        ends = []
        if m > 0:
            ends.append((m // 2 - 1, a_))  # leaves circle m//2 - 1 at a_
        if m + 1 < len(pts) - 1:
            ends.append((m // 2, b_))  # arrives on circle m//2 at b_
        for i, p in ends:
            k, sense = res.circles[i], res.senses[i]
            rad = (p - c[k]) / r[k]
            assert abs(rad @ t) < 1e-7, "a segment is not tangent to its circle"
            assert _sense_of(c[k], p, t) == sense, "a segment leaves or arrives against the sense"
    assert total == pytest.approx(res.length, rel=1e-12, abs=1e-9)
    # Arcs: dense points outside every other disk, and the arc's interior clear of the part
    # of its circle inside each other disk (law of cosines; a disk apart by less than the
    # gap tolerance touches the circle at one point, which closes it there too).
    for k, sense, a, width in arcs:
        if width == 0:
            continue
        dc = np.hypot(*(c - c[k]).T)
        near = np.nonzero((dc < r[k] + r + GAP) & (np.arange(len(r)) != k))[0]
        if near.size == 0:
            continue
        start = a if sense == 0 else a - width
        n = max(3, int(width / min(1e-3, 0.02 / r[k])) + 2)
        ang = start + np.linspace(0.0, width, n)[1:-1]
        p = c[k] + r[k] * np.column_stack([np.cos(ang), np.sin(ang)])
        dist = np.hypot(p[:, None, 0] - c[None, near, 0], p[:, None, 1] - c[None, near, 1])
        assert (dist - r[near]).min() > -1e-9 * scale, "an arc runs through another disk"
        for j in near:
            if dc[j] + r[j] <= r[k]:
                continue  # inside the circle: does not reach it
            assert dc[j] + r[k] > r[j], "an arc on a circle inside another disk"
            cos_half = (r[k] ** 2 + dc[j] ** 2 - r[j] ** 2) / (2 * r[k] * dc[j])
            half = math.acos(min(1.0, max(-1.0, cos_half)))
            phi = math.atan2(*(c[j] - c[k])[::-1])
            lo = (phi - half - start) % TWO_PI  # the covered part, from the arc's start
            hi = lo + 2 * half
            assert lo >= width - 1e-9 and hi <= TWO_PI + 1e-9, \
                "an arc passes where another disk covers or touches its circle"


def check_waypoints(plan, s, g, d: Disks):
    """The sampled path of the PlanResult: ends, no penetration (tests/brute_planning.py),
    and, independently again, no intersection with shapely polygons inscribed in the disks
    shrunk to the collision limit."""
    wp = plan.waypoints
    np.testing.assert_allclose(wp[0], s)
    np.testing.assert_allclose(wp[-1], g)
    tol = 1e-9 * float(d.radii.max()) + 2e-9
    assert path_penetration(wp, d.centers, d.radii) <= tol
    line = shapely.LineString(wp) if len(wp) > 1 and np.ptp(wp, axis=0).any() else None
    if line is not None:
        for (x, y), rad in zip(d.centers, _lim(d.radii)):
            if rad > 0:
                assert not line.intersects(shapely.Point(x, y).buffer(rad, quad_segs=32))
    assert plan.length >= plan.optimal_length * (1 - 1e-12)
    assert plan.length == pytest.approx(plan.optimal_length, rel=2e-4)


def compare(s, g, d: Disks, *, waypoints=True):
    """The kernel against the oracle, its path checked; returns the kernel's result."""
    s, g = np.asarray(s, float), np.asarray(g, float)
    ref = visibility_path(s, g, d)
    res = tangent.tangent_search(s, g, d)
    if not ref.success:
        assert "cannot be reached" in ref.message
        assert not res.success and not res.timed_out
        plan = tangent.tangent_path(s, g, d)
        assert not plan.success and "cannot be reached" in plan.message
        return res
    assert res.success
    assert res.length == pytest.approx(ref.optimal_length, rel=1e-9, abs=1e-12)
    check_path(res, s, g, d)
    if waypoints:
        plan = tangent.tangent_path(s, g, d)
        assert plan.success and plan.optimal_length == res.length
        check_waypoints(plan, s, g, d)
    return res


# --------------------------------------------------------------------------- the cities


def _raw(rng, n, extent, rmin, rmax, clusters=0):
    """Disks straight from the generator (overlapping, nested, touching: no clean-up)."""
    if clusters:
        centres = rng.uniform(0.15 * extent, 0.85 * extent, (clusters, 2))
        c = centres[rng.integers(0, clusters, n)] + rng.normal(0.0, 0.08 * extent, (n, 2))
    else:
        c = rng.uniform(0.0, extent, (n, 2))
    return Disks(c, rng.uniform(rmin, rmax, n), np.arange(n))


def _free_point(rng, d, lo, hi):
    while True:
        p = rng.uniform(lo, hi, 2)
        if np.all(np.hypot(*(d.centers - p).T) > d.radii + 1e-3):
            return p


def _on_circle(rng, d):
    """A point exactly on one circle (its formula, so within rounding), outside the others."""
    while True:
        k = int(rng.integers(len(d)))
        t = rng.uniform(0.0, TWO_PI)
        p = d.centers[k] + d.radii[k] * np.array([math.cos(t), math.sin(t)])
        others = np.arange(len(d)) != k
        if np.all(np.hypot(*(d.centers[others] - p).T) > d.radii[others] + 1e-3):
            return p


def _city(kind, seed):
    rng = np.random.default_rng(1000 + seed)
    if kind == "paper":
        _, d = paper_city(seed)
        return (START, GOAL, d) if seed == 0 else (_free_point(rng, d, (0, 0), (1e4, 5e3)),
                                                   _free_point(rng, d, (0, 0), (1e4, 5e3)), d)
    if kind == "dense":  # the paper's radii at 4x and 8x its density
        city = random_city(2000 * (1 + seed % 2), (1e4, 5e3), (20, 80), (200, 400), rng)
        d = blocking_disks(city, 300.0)
        return _free_point(rng, d, (0, 0), (1e4, 5e3)), _free_point(rng, d, (0, 0), (1e4, 5e3)), d
    if kind in ("overlap", "cluster"):  # heavy overlaps, nested and crossing circles
        d = (_raw(rng, 45, 100.0, 2.0, 12.0) if kind == "overlap"
             else _raw(rng, 60, 100.0, 1.0, 6.0, clusters=3))
        return (_free_point(rng, d, (-5, -5), (105, 105)),
                _free_point(rng, d, (-5, -5), (105, 105)), d)
    if kind == "on-circle":  # both ends exactly on a circle
        d = _raw(rng, 25, 60.0, 2.0, 9.0)
        return _on_circle(rng, d), _on_circle(rng, d), d
    raise ValueError(kind)


CITIES = ([("paper", k) for k in range(4)] + [("dense", k) for k in range(3)]
          + [("overlap", k) for k in range(5)] + [("cluster", k) for k in range(3)]
          + [("on-circle", k) for k in range(5)])


@pytest.mark.parametrize("kind,seed", CITIES, ids=[f"{k}-{s}" for k, s in CITIES])
def test_random_cities_match_the_oracle(kind, seed):
    s, g, d = _city(kind, seed)
    compare(s, g, d, waypoints=kind != "dense")


def test_straight_line_free():
    d = disks((5, 5, 1), (20, -3, 2))
    res = compare([0, 0], [30, 0], d)
    assert res.length == 30.0 and len(res.circles) == 0
    plan = tangent.tangent_path([0, 0], [30, 0], d)
    assert len(plan.waypoints) == 2 and "straight" in plan.message


def test_start_equals_goal():
    d = disks((0, 0, 2), (5, 0, 2))
    res = compare([0, 3], [0, 3], d)
    assert res.success and res.length == 0.0


def test_single_disk_closed_form():
    res = compare([-10, 0], [10, 0], disks((0, 0, 5)))
    assert res.length == pytest.approx(2 * math.sqrt(75) + 5 * (math.pi - 2 * math.acos(0.5)),
                                       rel=1e-12)


@pytest.mark.parametrize("inside", [False, True])
def test_walled_in(inside):
    # A ring of overlapping disks: the goal (or the start) inside it cannot be reached.
    ring = [(5 * math.cos(a), 5 * math.sin(a), 1.5)
            for a in np.linspace(0, 2 * math.pi, 13)[:-1]] + [(20, 8, 3)]
    s, g = ([0.2, -0.1], [25, 1]) if inside else ([25, 1], [0.2, -0.1])
    res = compare(s, g, disks(*ring))
    assert not res.success and res.bound == math.inf
    # and the search alone (no separation test) exhausts the unbounded graph
    alone = tangent.tangent_search(s, g, disks(*ring), check_separation=False)
    assert not alone.success and alone.bound == math.inf and alone.rounds > 1
    assert "cannot be reached" in alone.message


def test_end_inside_a_disk_is_refused():
    d = disks((0, 0, 2), (10, 0, 2))
    for s, g in (([0.5, 0.5], [20, 0]), ([-5, 0], [10.1, 0.2])):
        res = tangent.tangent_search(s, g, d)
        assert not res.success and "inside" in res.message


def test_ring_with_a_gap_is_left_through_the_gap():
    # The same ring with one disk missing: the only way out; a much longer path than the
    # straight line (the bound is widened over several rounds, each pruning exactly).
    angles = np.linspace(0, 2 * math.pi, 13)[:-1]
    ring = [(5 * math.cos(a), 5 * math.sin(a), 1.5) for a in angles[1:]]
    d = disks(*ring)
    res = compare([-0.3, 0.1], [-12, 0.5], d)
    assert res.rounds > 1
    assert res.length > 1.2 * math.hypot(11.7, 0.4)
    assert tangent.tangent_search([-0.3, 0.1], [-12, 0.5], d, bound=math.inf).length == \
        pytest.approx(res.length, rel=1e-12)


def test_inner_bitangent_is_taken():
    # Under the first disk, over the second: the path crosses between them on an inner
    # bitangent (the sense changes from one circle to the next); without inner tangents it
    # would go round both on one side, longer.
    d = disks((-6, 0, 4), (6, 0, 4))
    res = compare([-20, -6], [20, 6], d)
    assert len(res.circles) == 2 and res.senses[0] != res.senses[1]
    # Closed form, symmetric about the origin, which the inner tangent passes through: the
    # start's tangent sqrt(14^2 + 6^2 - 4^2), the arc on the first circle from the start's
    # lower contact to the origin's, and half the inner tangent sqrt(6^2 - 4^2), twice.
    start_contact = math.atan2(-6, -14) + math.acos(4 / math.hypot(14, 6))
    origin_contact = -math.acos(4 / 6)
    half = math.sqrt(14 ** 2 + 36 - 16) + 4 * (origin_contact - start_contact) + math.sqrt(20)
    assert res.length == pytest.approx(2 * half, rel=1e-12)
    # a small disk where the inner tangent crosses forces a longer way
    other = compare([-20, -6], [20, 6], disks((-6, 0, 4), (6, 0, 4), (0, 0, 0.5)))
    assert other.length > res.length


def test_arc_is_not_run_through_an_overlapping_disk():
    # A small disk sits across the big circle's top: going over the big disk must go round
    # it too (an arc through it would be shorter by the detour).
    d = disks((0, 0, 10), (0, 10.5, 2))
    res = compare([-20, 2], [20, 2], d)
    assert 1 in {d.index[k] for k in res.circles}
    # the detour really costs: without the small disk the path is shorter
    assert res.length > tangent.tangent_search([-20, 2], [20, 2], disks((0, 0, 10))).length + 0.1


def test_round_a_bump_and_back_onto_the_circle():
    # Along a big circle, round a small disk sitting across it, and back onto the big circle
    # in the same sense: the second arrival is dearer than the first plus the arc between
    # them, but that arc runs through the small disk, so the first does not dominate it.
    d = disks((0, 0, 10), (0, 10.3, 1.0))
    res = compare([-13, 3], [13, 4], d)
    assert list(res.circles) == [0, 1, 0] and len(set(res.senses)) == 1


def test_cone_of_the_ellipse_keeps_every_ray_that_reaches_it():
    # The scan stops when no open window points into the part of the ellipse |x - c| +
    # |x - goal| <= A beyond K: checked against rays sampled from the contact point (offset
    # by the radius across the ray, which the cone must allow for).
    rng = np.random.default_rng(3)
    wl = np.zeros((2, compiled.WINDOWS))
    wh = np.zeros((2, compiled.WINDOWS))
    reached = dead = 0
    for _ in range(4000):
        ri = rng.uniform(0.0, 8.0)
        F = rng.uniform(5.0, 60.0)
        A = F + rng.uniform(0.01, 10.0)
        K = rng.uniform(0.5, 40.0)
        psi_g = rng.uniform(-math.pi, math.pi)
        sense = int(rng.integers(2))
        alpha = rng.uniform(0.0, TWO_PI)
        wn = np.zeros(2, np.int64)
        wn[sense] = 1
        wl[sense, 0] = wh[sense, 0] = alpha
        goal = F * np.array([math.cos(psi_g), math.sin(psi_g)])
        p = ri * np.array([math.cos(alpha), math.sin(alpha)])
        psi = alpha + (math.pi / 2 if sense == 0 else -math.pi / 2)
        t = K + np.linspace(0.0, 2.0 * A, 4001)
        q = p + t[:, None] * np.array([math.cos(psi), math.sin(psi)])
        inside = (np.hypot(*q.T) + np.hypot(*(q - goal).T) <= A).any()
        alive = compiled._alive(wl, wh, wn, False, psi_g, F, A, K, ri)
        if inside:
            reached += 1
            assert alive, (ri, F, A, K, psi_g, sense, alpha)
        elif not alive:
            dead += 1
    assert reached > 100 and dead > 1000  # both outcomes occur


@pytest.mark.parametrize("gap", [0.0, 5e-7, 2e-6, 1e-4])
def test_gap_tolerance(gap):
    # Two disks side by side, the ends above and below their contact: a gap narrower than
    # the tolerance closes the passage (no inner tangent, the arcs blocked where they touch),
    # a wider one lets the path through on the inner bitangents.
    r1, r2 = 3.0, 4.0
    d = disks((0, 0, r1), (r1 + r2 + gap, 0, r2), (30, 30, 1))
    x = r1 + 0.1
    res = compare([x - 1.0, 12], [x + 1.5, -12], d)
    through = gap > GAP
    crossing = len(res.circles) == 2 and res.senses[0] != res.senses[1]
    assert crossing == through


def test_nested_and_identical_disks():
    compare([-10, 0], [10, 0.3], disks((0, 0, 5), (0, 0, 3), (1, 0, 2), (0.5, 0.5, 5)))
    compare([-10, 0.2], [10, 0.5], disks((0, 0, 5), (0, 0, 5), (4, 1, 2), (4, 1, 2)))


def test_end_exactly_on_a_circle_where_it_meets_another_disk_nearby():
    # The start on one circle next to an overlapping disk, the goal on a third circle.
    d = disks((0, 0, 5), (7, 0, 3), (0, 14, 4))
    s = np.array([5 * math.cos(2.0), 5 * math.sin(2.0)])
    g = np.array([4 * math.cos(-2.5), 14 + 4 * math.sin(-2.5)])
    compare(s, g, d)
    compare(g, s, d)


# --------------------------------------------------------------------------- the departures


def _tangents_between(a, ra, b, rb):
    """The (up to) four common tangents of two circles, brute force from the normal vector
    ``n`` of the line: ``n . a - c = ra``, ``n . b - c = +-rb`` (outer, inner). Returns
    (contact on a, contact on b, inner)."""
    d = math.hypot(*(b - a))
    u = (b - a) / d
    v = np.array([-u[1], u[0]])
    out = []
    for inner, k in ((False, (ra - rb) / d), (True, (ra + rb) / d)):
        if (not inner and not d > abs(ra - rb)) or (inner and not d > ra + rb + GAP):
            continue
        root = math.sqrt(max(1.0 - k * k, 0.0))
        for sign in (1.0, -1.0):
            n = k * u + sign * root * v
            out.append((a + ra * n, b - rb * n if inner else b + rb * n, inner))
    return out


def _tangents_to_point(c, r, p):
    """Contact points on the circle of the two tangents from ``p`` outside it."""
    dist = math.hypot(*(p - c))
    u = (p - c) / dist
    v = np.array([-u[1], u[0]])
    k = r / dist
    root = math.sqrt(max(1.0 - k * k, 0.0))
    return [c + r * (k * u + sign * root * v) for sign in (1.0, -1.0)]


def _classify(segments, c, lim, margin=1e-7):
    """For segments ``(key, a, b, ends)``: True / False where clearly free / blocked, None
    within ``margin`` of a tie. A segment's own end circles ``ends`` (touched by
    construction, at their radius, above the collision limit) only have to be clear of it.
    Each segment is tested against every disk whose centre lies within half its length plus
    the largest radius of its midpoint (a k-d tree on the centres), the others being too
    far to reach it."""
    from scipy.spatial import cKDTree

    if not segments:
        return []
    a = np.array([x[1] for x in segments])
    b = np.array([x[2] for x in segments])
    reach = 0.5 * np.hypot(*(b - a).T) + float(lim.max()) + 1.0
    near = cKDTree(c).query_ball_point(0.5 * (a + b), reach)
    out = []
    for (_key, a_, b_, ends), idx in zip(segments, near):
        idx = np.asarray(idx, dtype=int)
        gap = _seg_dist(c[idx], a_, b_) - lim[idx]
        if gap.size and gap.min() < -margin:
            out.append(False)
            continue
        own = np.isin(idx, ends)
        if np.any(gap[~own] < margin):
            out.append(None)
            continue
        out.append(bool(np.all(gap[own] >= 0.0)))
    return out


def brute_departures(s, g, d: Disks, circle):
    """Every free tangent segment leaving ``circle`` (or, -1, the start): dicts from (target,
    sense on the circle, contact angle) to the segment's far end [and their ties, left out of
    the comparison]."""
    c, r = d.centers, d.radii
    lim = np.maximum(_lim(r), 0.0)
    segments = []
    free, ties = {}, {}
    if circle < 0:
        for j in range(len(r)):
            if not math.hypot(*(s - c[j])) > r[j] * (1 + 1e-9) + 1e-9:
                continue
            for q in _tangents_to_point(c[j], r[j], s):
                ang = math.atan2(*(q - c[j])[::-1]) % TWO_PI
                segments.append(((j, _sense_of(c[j], q, q - s), round(ang, 7)), s, q, [j]))
    else:
        a, ra = c[circle], r[circle]
        for j in range(len(r)):
            if j == circle:
                continue
            for p, q, _inner in _tangents_between(a, ra, c[j], r[j]):
                ang = math.atan2(*(p - a)[::-1]) % TWO_PI
                segments.append(((j, _sense_of(a, p, q - p), round(ang, 7)), p, q,
                                 [circle, j]))
        dg = math.hypot(*(g - a))
        if abs(dg - ra) <= ra * 1e-9 + 1e-9:
            ang = math.atan2(*(g - a)[::-1]) % TWO_PI
            free[(-2, 0, round(ang, 7))] = free[(-2, 1, round(ang, 7))] = g
        elif dg > ra * (1 + 1e-9) + 1e-9:
            for p in _tangents_to_point(a, ra, g):
                ang = math.atan2(*(p - a)[::-1]) % TWO_PI
                segments.append(((-2, _sense_of(a, p, g - p), round(ang, 7)), p, g, [circle]))
    for (key, _a, q, _ends), state in zip(segments, _classify(segments, c, lim)):
        if state is True:
            free[key] = q
        elif state is None:
            ties[key] = q
    return free, ties


def kernel_departures(s, g, d, circle, bound=math.inf, cost=0.0):
    dep = tangent.departures(s, g, d, circle, bound=bound, cost=cost)
    if circle < 0:
        keys = {(int(j), int(sj), round(float(b) % TWO_PI, 7)) for j, sj, b in
                zip(dep["target"], dep["target_sense"], dep["target_angle"])}
    else:
        keys = {(int(j), int(si), round(float(a) % TWO_PI, 7)) for j, si, a in
                zip(dep["target"], dep["sense"], dep["angle"])}
    assert len(keys) == len(dep["target"]), "a departure listed twice"
    return keys, dep


def _same(kernel, free, ties):
    """Kernel keys equal the free brute-force ones, up to ties and the rounding of the key."""
    def close(key, pool):
        return any(k[0] == key[0] and k[1] == key[1] and
                   abs((k[2] - key[2] + math.pi) % TWO_PI - math.pi) < 2e-7 for k in pool)
    missing = [k for k in free if not close(k, kernel)]
    extra = [k for k in kernel if not close(k, free) and not close(k, ties)]
    return missing, extra


@pytest.mark.parametrize("seed", range(3))
def test_departures_are_exactly_the_free_tangents(seed):
    # Overlapping, occluding disks: for every circle (and the start), the kernel's departures
    # (generated through the windows' certificates, unbounded) are all the free tangent
    # segments, outer and inner, and the goal's tangents, found by brute force.
    rng = np.random.default_rng(seed)
    d = _raw(rng, 40, 60.0, 1.5, 6.0)
    s, g = _free_point(rng, d, (-3, -3), (63, 63)), _free_point(rng, d, (-3, -3), (63, 63))
    certified = found = tied = 0
    for circle in [-1, *range(len(d))]:
        kernel, dep = kernel_departures(s, g, d, circle)
        free, ties = brute_departures(s, g, d, circle)
        missing, extra = _same(kernel, free, ties)
        assert not missing and not extra, (circle, missing, extra)
        certified += dep["certified"]
        found += len(free)
        tied += len(ties)
    assert certified > 0  # the certificates were used, not only exact tests
    assert found > 10 * max(tied, 1)  # and the comparison is not vacuous


@pytest.mark.parametrize("buildings,side", [(1500, 4000.0), (400, 6000.0)])
def test_departures_in_a_city_reach_far(buildings, side):
    # The paper's radii at about 7x and 1.1x its density: tangents run for kilometres
    # between the buildings; the windows must close exactly (a sample of circles, the start).
    rng = np.random.default_rng(11)
    city = random_city(buildings, (side, side), (20, 80), (200, 400), rng)
    d = blocking_disks(city, 300.0)
    s, g = _free_point(rng, d, (0, 0), (side, side)), _free_point(rng, d, (0, 0), (side, side))
    longest = 0.0
    for circle in [-1, *rng.choice(len(d), 5, replace=False)]:
        kernel, dep = kernel_departures(s, g, d, int(circle))
        free, ties = brute_departures(s, g, d, int(circle))
        missing, extra = _same(kernel, free, ties)
        assert not missing and not extra, (circle, missing, extra)
        assert len(free) > 0
        longest = max(longest, float(dep["length"].max()) if len(dep["length"]) else 0.0)
    assert longest > 1000.0


def test_bounded_departures_keep_every_useful_tangent():
    # With a bound, and the circle reached at its least possible cost |s - c| - r, the
    # departures may only lose tangents that no path within the bound can use: those with
    # |s - c| - r + L + |q - goal| > bound (a lower bound of any path through them). This is
    # what the cells skipped outside the ellipse and the scan stopped by the cone must keep.
    rng = np.random.default_rng(5)
    d = _raw(rng, 40, 60.0, 1.5, 6.0)
    s, g = np.array([-2.0, 1.0]), np.array([62.0, 58.0])
    bound = 1.08 * math.hypot(*(g - s))
    kept = 0
    for circle in range(len(d)):
        a, ra = d.centers[circle], d.radii[circle]
        base = math.hypot(*(a - s)) - ra
        kernel, _ = kernel_departures(s, g, d, circle, bound=bound, cost=base)
        free, ties = brute_departures(s, g, d, circle)
        useful = {}
        for (j, sense, ang), q in free.items():
            p = a + ra * np.array([math.cos(ang), math.sin(ang)])
            if base + math.hypot(*(q - p)) + math.hypot(*(g - q)) <= bound * (1 - 1e-9):
                useful[(j, sense, ang)] = q
        missing, _ = _same(kernel, useful, ties)
        assert not missing, (circle, missing)
        kept += len(useful)
    assert kept > 0


# --------------------------------------------------------------------------- scale and misc


def test_16k_city_reference_length():
    sys.path.insert(0, str(ROOT / "bench"))
    try:
        from bench_scale import build
    finally:
        sys.path.remove(str(ROOT / "bench"))
    _city, d, s, g = build(16000, (20000.0, 20000.0), 0)
    res = tangent.tangent_search(s, g, d)
    assert res.success
    assert res.length == pytest.approx(27600.302432500954, rel=1e-9)
    check_path(res, s, g, d)
    assert res.lists < len(d) / 5  # the work follows the route
    plan = tangent.tangent_path(s, g, d)
    assert path_penetration(plan.waypoints, d.centers, d.radii) <= 1e-9 * 80 + 2e-9


def test_time_limit(monkeypatch):
    _, d = paper_city(3)
    monkeypatch.setattr(tangent, "SLICE", 1)
    plan = tangent.tangent_path(START, GOAL, d, time_limit=0.0)
    assert not plan.success and "gave up" in plan.message


def test_module_imports_without_numba():
    code = ("import sys; sys.modules['numba'] = None; "
            "import docopt_cli.planning.exact._tangent_numba as m; print(m.AVAILABLE)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         cwd=ROOT, check=True)
    assert out.stdout.strip() == "False"
