"""Exact shortest paths among polygons on a navigation mesh: Polyanya (Cui, Harabor &
Grastien, "Compromise-free Pathfinding on a Navigation Mesh", IJCAI 2017).

The free space (a box minus the blocking polygons) is triangulated once; a query is an A*
search whose nodes are an *interval* ``[a, b]`` on a mesh edge and a *root* ``r`` from which
every point of the interval is visible, the path so far ending at ``r`` (the start or an
obstacle corner). Expanding a node projects the interval through the triangle beyond it:

- the part of the far edges inside the cone ``r -> [a, b]`` is seen from ``r``: *observable*
  successors, same root;
- where an interval end is a corner of an obstacle, the part of the triangle behind it
  (outside the cone) is seen from that corner: *non-observable* successors, rooted at the
  corner (a shortest path turns only there);
- a root on the edge it looks through (a corner the path turns round, the start on an edge
  or a vertex) sees the whole next triangle (a *full* node; one after the other they fan
  round the corner).

The heuristic is the exact length from the root through the interval to the goal (the goal
reflected across the interval's line when it lies on the root's side), which never
overestimates; a node whose root was reached more cheaply before is pruned (the paper's
root-level pruning). The first goal reached at a cost no open node can beat is the
Euclidean shortest path among the polygons inside the box (any angle, turning only at
obstacle corners). No visibility test is ever made: the mesh is the free space.

Two prunings on top of the paper's: pockets of the mesh (triangles hanging from the rest by
one edge, found once by peeling leaves of the dual graph) are not entered unless they hold the
goal, since a path that enters a pocket leaves through the edge it came in by; and the ends'
connected components are compared before searching.

The search runs on numpy arrays, a batch of nodes at a time (see :class:`_Search`): the open
nodes are expanded in waves, every node whose estimate lies below a bound together, the bound
growing from wave to wave; the answer is the same as A*'s, since the search ends only when no
open node's estimate is below the cost of the best path found. A node whose cone crosses a
triangle to a single far edge (Polyanya's one-successor case, most nodes) is moved on through a
few triangles in the same step by a lighter kernel.

With numba installed (the ``fast`` extra) the same search runs instead as a plain scalar A*
with a binary heap, compiled (:mod:`._polyanya_numba`: a node's successors and the
tolerances are those of the waves, the order is A*'s; about 1 µs a node): on the whole of
Monaco, corner to corner, 0.3-0.6 s and 0.4-0.5 M nodes, against 1.8-3.6 s and 0.7-1.1 M
nodes for the waves. Its first call in a new environment compiles it (8-15 s on the 2-core
benchmark machine, then cached on disk; a later process loads it in about 0.6 s).
``NavMesh.path(..., kernel=...)`` or :data:`KERNEL` choose.

The mesh is the constrained Delaunay triangulation of the free space. With ``pythoncdt``
installed (the ``geo`` extra) it is made by the CDT library (Amirkhanov; MPL-2.0) in one piece:
every ring's edges are constraints, and the triangles outside the box or in a hole are erased
by the parity of the rings crossed from outside (Monaco SW -> NE, 97,000 triangles in 0.23 s).
Otherwise, GEOS's (:func:`shapely.constrained_delaunay_triangles`) is used, strip by strip: its
hole joining grows
about quadratically with the number of holes (a city is one polygon with 12,580 holes), so
the box is cut by vertical lines into strips of a few thousand vertices; the polygons' edges
are split beforehand where they cross a cut, with the same computed point for both strips,
so that the strips' triangles share their edges exactly (checked; else one piece); the strips
are triangulated on :data:`MESH_THREADS` threads (GEOS releases the GIL). Adjacency,
corners, pockets and the point-location grid (:func:`~..obstacles.polygons.box_grid` on the
triangles' boxes) are numpy.

Tolerances. ``tolerance`` (default :data:`~..obstacles.polygons.POLYGON_TOLERANCE`, 1e-6 m) is the
package's boundary tolerance: an end within it of a building counts as on its boundary. The
search's geometric decisions (is a vertex on a ray, is a root on an edge's line) use
:data:`GEOMETRIC_TOLERANCE`, 1e-9 m, about a thousand times the rounding error of the cross
products for coordinates of 10 km, so that they are consistent from one triangle to the next;
waypoints are always vertices (or the ends), so lengths carry no tolerance.
"""

from __future__ import annotations

import math
import os
import time
from dataclasses import dataclass, field

import numpy as np

from ..obstacles.polygons import POLYGON_TOLERANCE, Polygons, box_grid
from ..paths import ellipse_box, path_length
from ..result import MESSAGES, PlanResult, PlanStatus

#: Distance [m] below which the search takes a point to be on a line (a vertex on a ray, a
#: root on an edge's line) and an interval end to be at a vertex.
GEOMETRIC_TOLERANCE = 1e-9

#: Relative slack of the root-level pruning: a corner reached within this fraction of its
#: best cost is expanded again (equal-cost paths round an obstacle both count).
ROOT_SLACK = 1e-12

#: The search's implementation when :meth:`NavMesh.path` is not told: ``"auto"`` (the
#: compiled scalar A* of :mod:`._polyanya_numba` when numba is installed and the mesh has at
#: least :data:`COMPILED_MIN_TRIANGLES`, else the numpy waves of :class:`_Search`),
#: ``"numba"`` or ``"numpy"``.
KERNEL = "auto"

#: Meshes below this many triangles are searched by the numpy waves under ``"auto"``: their
#: search takes hundredths of a second, less than loading the compiled kernel in a new
#: process (about 0.6 s; its first compile in an environment 8-15 s). Above it the waves'
#: overhead grows quickly (0.7 s for 10,000 nodes of Monaco's 1.1 km route, 3 s for 87,000).
COMPILED_MIN_TRIANGLES = 2_000

#: The triangulation of the free space: ``"auto"`` (the CDT library through ``pythoncdt``
#: when installed, the ``geo`` extra, else GEOS), ``"cdt"`` or ``"geos"``. Any triangulation
#: of the free space is a navigation mesh: the paths are the same, only the build time
#: differs (Monaco SW -> NE, 97,000 triangles: CDT 0.23 s in one piece, GEOS 6.5 s in one
#: piece, 0.75 s in strips on two threads).
TRIANGULATOR = "auto"

#: Threads triangulating the strips of a mesh at once (GEOS releases the GIL).
MESH_THREADS = min(4, len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity")
                   else os.cpu_count() or 1)

#: Triangles with a height below this [m] are flipped against their longest edge (a zero-area
#: triangle from collinear vertices has no inside to look through).
SLIVER_HEIGHT = 1e-9

@dataclass(frozen=True)
class MeshPath:
    """The answer of :meth:`NavMesh.path`.

    Attributes
    ----------
    success : bool
        A path was found.
    message : str
        What happened, for the user.
    waypoints : ndarray, shape (k, 2)
        Start, the corners turned round, goal [m] (empty on failure).
    length : float
        Length of the polyline [m] (``inf`` on failure).
    exact : bool
        The path is the shortest among the polygons, not only inside the mesh's box: every
        path as short lies in the ellipse with foci at the ends and major axis ``length``,
        and that ellipse lies inside the box.
    expanded : int
        Search nodes taken from the open list.
    generated : int
        Search nodes pushed on it.
    planning_time : float
        Wall time [s].
    status : PlanStatus
        How the query ended (every failure gives its own).
    """

    success: bool
    message: str
    waypoints: np.ndarray = field(repr=False)
    length: float = math.inf
    exact: bool = False
    expanded: int = 0
    generated: int = 0
    planning_time: float = 0.0
    status: PlanStatus = PlanStatus.FOUND


def numba_available() -> bool:
    """Whether numba (the ``fast`` extra) can be imported, for the compiled search kernel.
    The first call imports it (about half a second), not the import of this module."""
    from . import _polyanya_numba

    return _polyanya_numba.AVAILABLE


_PRELOAD: list = []


def _load_kernel() -> None:
    """One compiled search on a one-square mesh: numba imported, the kernel loaded (or
    compiled) for the argument types of every search."""
    square = Polygons.from_rings([np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])])
    NavMesh(square, box=(-1.0, -1.0, 2.0, 2.0)).path((-0.5, 0.5), (1.5, 0.5), kernel="numba")


def preload_kernel(vertices: int) -> None:
    """Start loading the compiled search kernel in a background thread (once a process) when
    the mesh about to be built, over ``vertices`` polygon corners, will likely be searched
    by it: importing numba and loading the cached kernel (about 1 s in a fresh process) then
    overlaps the mesh's build instead of following it. A no-op without numba, under
    ``KERNEL = "numpy"``, or for small meshes."""
    if _PRELOAD or KERNEL == "numpy" or 2 * vertices < COMPILED_MIN_TRIANGLES:
        return
    import importlib.util
    import threading

    if importlib.util.find_spec("numba") is None:
        return
    thread = threading.Thread(target=_load_kernel, name="doc-aero-kernel-load", daemon=True)
    _PRELOAD.append(thread)
    thread.start()


def default_box(polygons: Polygons, *points, margin: float | None = None) -> np.ndarray:
    """The bounding box of the polygons and the points, widened on every side by ``margin``
    [m] (default 5 % of its larger side plus 100 m): ``(xmin, ymin, xmax, ymax)`` [m]."""
    los, his = [], []
    if len(polygons):
        b = polygons.bounds()
        los.append(b[:, :2].min(axis=0))
        his.append(b[:, 2:].max(axis=0))
    for p in points:
        q = np.asarray(p, dtype=float).reshape(-1, 2)
        los.append(q.min(axis=0))
        his.append(q.max(axis=0))
    if not los:
        raise ValueError("polygons and points: nothing to bound")
    lo, hi = np.min(los, axis=0), np.max(his, axis=0)
    if margin is None:
        margin = 0.05 * float(np.max(hi - lo)) + 100.0
    return np.concatenate([lo - margin, hi + margin])


#: Memory a navigation mesh takes while it is built, per polygon vertex in its box [bytes]:
#: the free space (shapely), the triangulation (CDT or GEOS) and the mesh's tables. Measured
#: 1,380-1,510 bytes with CDT and 1,590-1,700 with GEOS (peak resident memory, 160,000 and
#: 640,000 vertices of octagons, 2026-12-25), with room to spare.
MESH_BYTES_PER_VERTEX = 2000
#: Fixed part of a mesh build [bytes].
MESH_BASE_BYTES = 20e6


def mesh_bytes(polygons: Polygons, box) -> tuple[float, int]:
    """``(bytes, vertices)``: an upper estimate of the memory building a :class:`NavMesh` of
    ``box`` takes, from the vertices of the polygons whose bounding boxes meet the box (all of
    a polygon's vertices when the box cuts it), before anything is built."""
    b = np.asarray(box, dtype=float).reshape(4)
    if len(polygons) == 0:
        return MESH_BASE_BYTES, 4
    pb = polygons.bounds()
    meet = (pb[:, 2] >= b[0]) & (pb[:, 0] <= b[2]) & (pb[:, 3] >= b[1]) & (pb[:, 1] <= b[3])
    counts = np.diff(polygons.offsets)
    n = int(counts[meet].sum()) + 4
    return MESH_BASE_BYTES + MESH_BYTES_PER_VERTEX * n, n


def mesh_too_big(polygons: Polygons, box, memory_limit: float | None) -> str | None:
    """Why a mesh of ``box`` may not be built under ``memory_limit`` [bytes], or None."""
    if memory_limit is None:
        return None
    need, n = mesh_bytes(polygons, box)
    if need <= memory_limit:
        return None

    def gb(x):
        return f"{x / 1e9:.2f} GB" if x >= 1e8 else f"{x / 1e6:.3g} MB"
    return (f"the exact planner would need about {gb(need)} for its navigation mesh ({n:,} "
            f"polygon vertices in the mesh's box, of the city's {len(polygons.vertices):,}), "
            f"more than planner.memory_limit ({gb(memory_limit)})")


# -- building the mesh -----------------------------------------------------------------------


def _cuts(xs_sorted, lo, hi, count):
    """``count - 1`` abscissae between ``lo`` and ``hi`` splitting the vertices into strips of
    about equal counts, each in the middle of the widest gap between vertices near its
    quantile (so no vertex, and no vertical edge, lies on a cut)."""
    n = len(xs_sorted)
    cuts: list[float] = []
    for k in range(1, count):
        i = int(k * n / count)
        window = xs_sorted[max(i - 64, 0):min(i + 64, n)]
        gaps = np.diff(window)
        if gaps.size == 0 or gaps.max() <= 0:
            continue
        w = int(np.argmax(gaps))
        c = 0.5 * float(window[w] + window[w + 1])
        if lo < c < hi and (not cuts or c > cuts[-1]):
            cuts.append(c)
    return np.array(cuts)


def _split_at_cuts(vertices, nxt, poly_of, cuts):
    """The rings with a vertex added where an edge crosses a cut (at exactly ``x = cut``),
    in order along the edge: ``(vertices, poly_of)`` of the new rings."""
    a, b = vertices, vertices[nxt]
    k0 = np.searchsorted(cuts, np.minimum(a[:, 0], b[:, 0]))
    k1 = np.searchsorted(cuts, np.maximum(a[:, 0], b[:, 0]))
    count = 1 + (k1 - k0)
    owner = np.repeat(np.arange(len(a)), count)
    pos = np.arange(int(count.sum())) - np.repeat(np.cumsum(count) - count, count)
    out = vertices[owner].copy()
    extra = pos > 0
    e, j = owner[extra], pos[extra] - 1
    rising = b[e, 0] > a[e, 0]
    c = cuts[np.where(rising, k0[e] + j, k1[e] - 1 - j)]
    t = (c - a[e, 0]) / (b[e, 0] - a[e, 0])
    out[extra, 0] = c
    out[extra, 1] = a[e, 1] + t * (b[e, 1] - a[e, 1])
    return out, poly_of[owner]


def _free_space(polygons: Polygons, box, cuts):
    """The box minus the polygons as a shapely geometry, with the rings split at the cuts."""
    import shapely

    x0, y0, x1, y1 = (float(v) for v in box)
    shell = shapely.linearrings([[x0, y0], [x1, y0], [x1, y1], [x0, y1]])
    if len(polygons) == 0:
        return shapely.polygons(shell)
    verts, owner = _split_at_cuts(polygons.vertices, polygons.next, polygons.poly_of, cuts)
    b = polygons.bounds()
    inside = (b[:, 0] > x0) & (b[:, 1] > y0) & (b[:, 2] < x1) & (b[:, 3] < y1)
    meets = (b[:, 2] >= x0) & (b[:, 0] <= x1) & (b[:, 3] >= y0) & (b[:, 1] <= y1)
    keep_vertex = meets[owner]
    _, owner = np.unique(owner[keep_vertex], return_inverse=True)
    rings = shapely.linearrings(verts[keep_vertex], indices=owner)
    if inside.all():
        free = shapely.polygons(shell, holes=rings)  # disjoint polygons: valid as it stands
        if shapely.is_valid(free):
            return free
    box_poly = shapely.polygons(shell)
    inner = inside[meets]
    if inner.any() and not inner.all():
        # Polygons crossing the box: the box minus those (few), then the ones inside as holes
        # of the part that holds them (disjoint polygons: valid as it stands).
        crossing = shapely.polygons(rings[~inner])
        parts = shapely.get_parts(shapely.difference(box_poly, shapely.union_all(crossing)))
        holes = rings[inner]
        at = shapely.get_point(holes, 0)
        hole_i, part_i = shapely.STRtree(parts).query(at, predicate="within")
        if len(hole_i) == len(holes) and np.array_equal(np.sort(hole_i), np.arange(len(holes))):
            owner = np.empty(len(holes), dtype=np.int64)
            owner[hole_i] = part_i
            pieces = []
            for k, part in enumerate(parts):
                own = list(holes[owner == k])
                pieces.append(shapely.Polygon(part.exterior, [*part.interiors, *own]))
            free = shapely.MultiPolygon(pieces) if len(pieces) > 1 else pieces[0]
            if shapely.is_valid(free):
                return free
    # Polygons not disjoint (one inside another, overlapping): the union's way, slower.
    return shapely.difference(box_poly, shapely.union_all(shapely.polygons(rings)))


def _triangulate(free, box, cuts):
    """Triangles ``(m, 3, 2)`` of the free space, strip by strip (the strips between the
    cuts)."""
    import shapely

    x0, y0, x1, y1 = (float(v) for v in box)
    edges = np.concatenate([[x0], cuts, [x1]])

    def clip(i):
        piece = free if len(edges) == 2 else shapely.clip_by_rect(free, edges[i], y0,
                                                                  edges[i + 1], y1)
        if not shapely.is_valid(piece):
            piece = shapely.intersection(free, shapely.box(edges[i], y0, edges[i + 1], y1))
        return piece

    def strip(piece):
        if piece.is_empty:
            return np.empty((0, 3, 2))
        try:
            tri = shapely.get_parts(shapely.constrained_delaunay_triangles(piece))
        except shapely.errors.GEOSException as err:
            raise ValueError(f"the free space could not be triangulated (GEOS: {err}); are "
                             "the polygons disjoint and simple?") from err
        return shapely.get_coordinates(tri).reshape(-1, 4, 2)[:, :3]

    # The strips are cut out one after the other (every cut reads the one free space), then
    # triangulated on several cores, each thread on a geometry of its own (GEOS releases the
    # GIL), each the same triangles as alone, put together in the strips' order.
    pieces = [clip(i) for i in range(len(edges) - 1)]
    workers = min(MESH_THREADS, len(pieces))
    if workers > 1:
        from concurrent.futures import ThreadPoolExecutor

        with ThreadPoolExecutor(workers) as pool:
            parts = list(pool.map(strip, pieces))
    else:
        parts = [strip(piece) for piece in pieces]
    return np.concatenate(parts) if parts else np.empty((0, 3, 2))


def _cdt_module(triangulator: str | None):
    """The ``pythoncdt`` module when it is to triangulate (:data:`TRIANGULATOR`), else None."""
    choice = TRIANGULATOR if triangulator is None else triangulator
    if choice not in ("auto", "cdt", "geos"):
        raise ValueError(f"triangulator: expected 'auto', 'cdt' or 'geos', not {choice!r}")
    if choice == "geos":
        return None
    try:
        import pythoncdt
    except ImportError:
        if choice == "cdt":
            raise ImportError("triangulator 'cdt' needs pythoncdt: pip install "
                              "'doc-aero[geo]'") from None
        return None
    return pythoncdt


def _cdt_triangles(cdt, free):
    """``(vertices, triangles)`` of the free space (a shapely Polygon or MultiPolygon) by the
    CDT library: every ring's edges are constraints, and the triangles outside the box or
    inside a hole (an even number of rings crossed from outside) are erased. Equal
    coordinates (rings touching at a point) are one vertex."""
    import shapely

    rings = shapely.get_rings(shapely.get_parts(free))
    coords, ring = shapely.get_coordinates(rings, return_index=True)
    last = np.ones(len(ring), dtype=bool)  # each ring's closing point repeats its first
    last[:-1] = ring[1:] != ring[:-1]
    coords, ring = coords[~last], ring[~last]
    if len(coords) < 3:
        return np.empty((0, 2)), np.empty((0, 3), dtype=np.int64)
    start = np.ones(len(ring), dtype=bool)
    start[1:] = ring[1:] != ring[:-1]
    first = np.flatnonzero(start)
    nxt = np.arange(1, len(ring) + 1)
    ends = np.append(first[1:], len(ring)) - 1
    nxt[ends] = first
    vertices, ids = _unique_points(coords)
    edges = np.column_stack([ids, ids[nxt]])
    edges = edges[edges[:, 0] != edges[:, 1]]
    t = cdt.Triangulation(cdt.VertexInsertionOrder.AUTO,
                          cdt.IntersectingConstraintEdges.NOT_ALLOWED, 0.0)
    try:
        t.insert_vertices(np.ascontiguousarray(vertices, dtype=np.float64))
        t.insert_edges(np.ascontiguousarray(edges, dtype=np.uint32))
        t.erase_outer_triangles_and_holes()
    except Exception as err:  # the library's own errors (intersecting or duplicate edges)
        raise ValueError(f"the free space could not be triangulated (CDT: {err}); are the "
                         "polygons disjoint and simple?") from err
    tri = t.triangles_array()["vertices"].astype(np.int64)
    if t.vertices_count() != len(vertices):  # the triangles must index our vertices: CDT
        # adds none for constraints that do not cross (the super-triangle's are erased)
        raise ValueError("the free space could not be triangulated (CDT added vertices)")
    return vertices, tri


def _unique_points(points):
    """``(unique, ids)``: the distinct rows of ``points`` (n, 2), sorted, and each row's id."""
    order = np.lexsort((points[:, 1], points[:, 0]))
    s = points[order]
    new = np.ones(len(s), dtype=bool)
    new[1:] = np.any(s[1:] != s[:-1], axis=1)
    ids = np.empty(len(points), dtype=np.int64)
    ids[order] = np.cumsum(new) - 1
    return s[new], ids


def _unique_vertices(corners):
    """Vertex ids of the triangles' corners (equal coordinates, one vertex)."""
    vertices, ids = _unique_points(corners.reshape(-1, 2))
    return vertices, ids.reshape(-1, 3)


def _adjacency(tri, n_vertices):
    """For each triangle edge ``i`` (``tri[t, i] -> tri[t, i+1]``) the triangle across it
    (-1 on the boundary) and that edge's index there."""
    m = len(tri)
    a = tri.ravel()
    b = tri[:, [1, 2, 0]].ravel()
    key = np.minimum(a, b) * np.int64(n_vertices) + np.maximum(a, b)
    order = np.argsort(key, kind="stable")
    k = key[order]
    same = k[1:] == k[:-1]
    if np.any(same[1:] & same[:-1]):
        raise ValueError("the triangulation is not a manifold (an edge with three triangles)")
    nbr = np.full(3 * m, -1, dtype=np.int64)
    nbr_edge = np.full(3 * m, -1, dtype=np.int64)
    i = np.nonzero(same)[0]
    e1, e2 = order[i], order[i + 1]
    nbr[e1], nbr[e2] = e2 // 3, e1 // 3
    nbr_edge[e1], nbr_edge[e2] = e2 % 3, e1 % 3
    return nbr.reshape(m, 3), nbr_edge.reshape(m, 3)


def _flip_slivers(vertices, tri, nbr, nbr_edge, height=SLIVER_HEIGHT):
    """Flip the longest edge of each triangle flatter than ``height`` [m] with the triangle
    across it, where that edge is free and both new triangles have a positive area. Returns
    the number of flips (arrays changed in place)."""
    def area2(i, j, k):
        (ax, ay), (bx, by), (cx, cy) = vertices[i], vertices[j], vertices[k]
        return (bx - ax) * (cy - ay) - (by - ay) * (cx - ax)

    def heights(ts):
        p = vertices[tri[ts]]
        e = p[:, [1, 2, 0]] - p
        ln = np.hypot(e[..., 0], e[..., 1])
        a2 = e[:, 0, 0] * e[:, 1, 1] - e[:, 0, 1] * e[:, 1, 0]
        return np.abs(a2) / np.maximum(ln.max(axis=1), 1e-300), ln.argmax(axis=1)

    flips = 0
    todo = np.nonzero(heights(np.arange(len(tri)))[0] < height)[0].tolist()
    for _ in range(4):
        again = []
        for t in todo:
            h, k = heights(np.array([t]))
            if h[0] >= height:
                continue
            k = int(k[0])
            n, m = int(nbr[t, k]), int(nbr_edge[t, k])
            if n < 0:
                continue
            a, b, p = tri[t, k], tri[t, (k + 1) % 3], tri[t, (k + 2) % 3]
            q = tri[n, (m + 2) % 3]
            if area2(a, q, p) <= 0 or area2(q, b, p) <= 0:
                continue
            # Old neighbours: t's (b, p) and (p, a); n's (a, q) and (q, b).
            n_bp, e_bp = nbr[t, (k + 1) % 3], nbr_edge[t, (k + 1) % 3]
            n_pa, e_pa = nbr[t, (k + 2) % 3], nbr_edge[t, (k + 2) % 3]
            n_aq, e_aq = nbr[n, (m + 1) % 3], nbr_edge[n, (m + 1) % 3]
            n_qb, e_qb = nbr[n, (m + 2) % 3], nbr_edge[n, (m + 2) % 3]
            tri[t] = (a, q, p)  # edges a->q, q->p, p->a
            tri[n] = (q, b, p)  # edges q->b, b->p, p->q
            nbr[t], nbr_edge[t] = (n_aq, n, n_pa), (e_aq, 2, e_pa)
            nbr[n], nbr_edge[n] = (n_qb, n_bp, t), (e_qb, e_bp, 1)
            for who, edge, tt, kk in ((n_aq, e_aq, t, 0), (n_pa, e_pa, t, 2),
                                      (n_qb, e_qb, n, 0), (n_bp, e_bp, n, 1)):
                if who >= 0:
                    nbr[who, edge], nbr_edge[who, edge] = tt, kk
            flips += 1
            again.extend([t, n])
        if not again:
            break
        todo = again
    return flips


def _morton(points):
    """Z-order keys of points (16 bits a coordinate), for memory locality."""
    lo, hi = points.min(axis=0), points.max(axis=0)
    q = ((points - lo) / np.maximum(hi - lo, 1e-300) * 65535.0).astype(np.uint64)

    def spread(v):
        v = (v | (v << np.uint64(8))) & np.uint64(0x00FF00FF)
        v = (v | (v << np.uint64(4))) & np.uint64(0x0F0F0F0F)
        v = (v | (v << np.uint64(2))) & np.uint64(0x33333333)
        return (v | (v << np.uint64(1))) & np.uint64(0x55555555)

    return spread(q[:, 0]) | (spread(q[:, 1]) << np.uint64(1))


def _spatial_order(vertices, tri, nbr, nbr_edge):
    """Vertices and triangles renumbered along a Z-order curve: neighbours in the plane
    are mostly neighbours in memory, which the search's gathers run much faster on."""
    if len(tri) == 0:
        return vertices, tri, nbr, nbr_edge
    vo = np.argsort(_morton(vertices), kind="stable")
    new_v = np.empty(len(vo), dtype=np.int64)
    new_v[vo] = np.arange(len(vo))
    vertices, tri = vertices[vo], new_v[tri]
    to = np.argsort(_morton(vertices[tri].mean(axis=1)), kind="stable")
    new_t = np.empty(len(to), dtype=np.int64)
    new_t[to] = np.arange(len(to))
    tri, nbr, nbr_edge = tri[to], nbr[to], nbr_edge[to]
    nbr = np.where(nbr >= 0, new_t[np.maximum(nbr, 0)], -1)
    return vertices, tri, nbr, nbr_edge


def _pockets(nbr):
    """Peel the leaves of the dual graph: for each triangle, the edge through which it hangs
    from the rest (-1 for the triangles that remain, 3 for a component peeled away
    entirely). A path entering a pocket through that edge must leave through it again."""
    from collections import deque

    m = len(nbr)
    nb = nbr.tolist()
    degree = (nbr >= 0).sum(axis=1).tolist()
    exit_edge = [-1] * m
    dead = [False] * m
    queue = deque(int(t) for t in np.nonzero(np.asarray(degree) <= 1)[0])
    while queue:
        t = queue.popleft()
        if dead[t]:
            continue
        dead[t] = True
        exit_edge[t] = 3
        for k in range(3):
            u = nb[t][k]
            if u >= 0 and not dead[u]:
                exit_edge[t] = k
                degree[u] -= 1
                if degree[u] == 1:
                    queue.append(u)
                break
    return np.asarray(exit_edge, dtype=np.int64)


class NavMesh:
    """The free space among blocking polygons inside a box, triangulated, for exact
    shortest-path queries (:meth:`path`, Polyanya).

    Parameters
    ----------
    polygons : Polygons
        Blocking polygons: disjoint simple polygons without holes (as
        :meth:`~..cities.PolygonCity.blocking` makes them). Overlapping or nested ones
        are merged first (their union, slower).
        Polygons that touch should be merged first: the mesh takes the point where they
        touch as closed, so no path passes between them there (the visibility planner
        would let one through).
    box : array_like, shape (4,), optional
        ``(xmin, ymin, xmax, ymax)`` [m]; by default the polygons' bounding box. Polygons may
        cross it (the free space is the box minus their union).
    margin : float, optional
        Widening of the box on every side [m]; by default 5 % of the polygons' span plus 100 m
        when ``box`` is None (so that routes round the polygons exist), 0 otherwise.
    tolerance : float
        An end within this distance [m] of a building counts as on its boundary.
    strip_vertices : int
        About this many vertices per strip of GEOS's triangulation (its cost grows about
        quadratically with a strip's holes); the CDT library takes the free space in one piece.
    triangulator : {"auto", "cdt", "geos"}, optional
        By default :data:`TRIANGULATOR`. Under ``"auto"``, a free space that CDT refuses (a
        ring's vertex on another's edge) goes to GEOS; :attr:`triangulator` says which ran.

    Notes
    -----
    Paths leaving the box are not considered: the box's sides are walls. :meth:`path` says
    whether its answer is also the shortest path among the polygons in the whole plane (see
    :attr:`MeshPath.exact`); :func:`polyanya_path` widens the box until it is.
    """

    def __init__(self, polygons: Polygons, box=None, margin: float | None = None, *,
                 tolerance: float = POLYGON_TOLERANCE, strip_vertices: int = 4000,
                 triangulator: str | None = None):
        t0 = time.perf_counter()
        if not isinstance(polygons, Polygons):
            raise TypeError(f"polygons: expected Polygons, not {type(polygons).__name__}")
        if tolerance <= 0:
            raise ValueError("tolerance: must be > 0")
        self.polygons = polygons
        self.tolerance = float(tolerance)
        if box is None:
            if len(polygons) == 0:
                raise ValueError("box: required when there are no polygons")
            box = default_box(polygons, margin=margin)
        else:
            box = np.asarray(box, dtype=float).reshape(4)
            if margin is not None:
                box = box + np.array([-margin, -margin, margin, margin])
        if not (box[2] > box[0] and box[3] > box[1]) or not np.all(np.isfinite(box)):
            raise ValueError(f"box: needs xmin < xmax and ymin < ymax, got {box.tolist()}")
        self.box = box
        verts = polygons.vertices
        inside = (verts[:, 0] > box[0]) & (verts[:, 0] < box[2])
        xs = np.sort(np.concatenate([verts[inside, 0], box[[0, 2]]]))
        count = max(1, math.ceil(len(xs) / max(int(strip_vertices), 100)))
        self.stitched = True
        cdt = _cdt_module(triangulator)
        if cdt is not None:  # one piece: no cuts
            free = _free_space(polygons, box, np.empty(0))
            cuts = np.empty(0)
            try:
                vertices, tri = _cdt_triangles(cdt, free)
            except ValueError:  # a valid free space CDT refuses (a vertex on another ring's
                if triangulator == "cdt":  # edge, where rings touch): GEOS takes it
                    raise
                cdt = None
        if cdt is None:
            cuts = _cuts(xs, box[0], box[2], count)
            free = _free_space(polygons, box, cuts)
            vertices, tri = _unique_vertices(_triangulate(free, box, cuts))
        #: The triangulation used: ``"cdt"`` or ``"geos"``.
        self.triangulator = "geos" if cdt is None else "cdt"
        nbr, nbr_edge = _adjacency(tri, len(vertices))
        if cuts.size:
            on_cut = self._boundary_on_cuts(vertices, tri, nbr, cuts)
            if on_cut:  # the strips did not meet edge to edge: triangulate in one piece
                self.stitched = False
                corners = _triangulate(free, box, np.empty(0))
                vertices, tri = _unique_vertices(corners)
                nbr, nbr_edge = _adjacency(tri, len(vertices))
        self._finish(vertices, tri, nbr, nbr_edge)
        self._tables()
        self.build_time = time.perf_counter() - t0

    @staticmethod
    def _boundary_on_cuts(vertices, tri, nbr, cuts) -> int:
        """Boundary edges lying on a cut (none when the strips met edge to edge)."""
        t, k = np.nonzero(nbr < 0)
        a, b = vertices[tri[t, k]], vertices[tri[t, (k + 1) % 3]]
        return int(np.sum((a[:, 0] == b[:, 0]) & np.isin(a[:, 0], cuts)))

    def _finish(self, vertices, tri, nbr, nbr_edge):
        p = vertices[tri]
        a2 = (p[:, 1, 0] - p[:, 0, 0]) * (p[:, 2, 1] - p[:, 0, 1]) - \
            (p[:, 1, 1] - p[:, 0, 1]) * (p[:, 2, 0] - p[:, 0, 0])
        cw = a2 < 0
        if cw.any():  # GEOS gives clockwise triangles: make them counter-clockwise
            tri[cw] = tri[cw][:, [0, 2, 1]]
            nbr, nbr_edge = _adjacency(tri, len(vertices))
        self.flips = _flip_slivers(vertices, tri, nbr, nbr_edge)
        vertices, tri, nbr, nbr_edge = _spatial_order(vertices, tri, nbr, nbr_edge)
        #: Vertices [m], shape (n, 2).
        self.vertices = vertices
        #: Triangles (vertex ids, counter-clockwise), shape (m, 3).
        self.triangles = tri
        #: Triangle across edge ``i`` (``triangles[t, i] -> triangles[t, i+1]``), -1 for a wall.
        self.neighbours = nbr
        #: That edge's index in the triangle across.
        self.neighbour_edge = nbr_edge
        # Free angle round each vertex: corners where a shortest path may turn are those of
        # at least pi (convex or straight obstacle corners); a little slack keeps them all.
        p = vertices[tri]
        u = p[:, [1, 2, 0]] - p
        w = p[:, [2, 0, 1]] - p
        ang = np.arctan2(np.abs(u[..., 0] * w[..., 1] - u[..., 1] * w[..., 0]),
                         (u * w).sum(axis=-1))
        free_angle = np.bincount(tri.ravel(), ang.ravel(), minlength=len(vertices))
        #: Whether a shortest path may turn at each vertex.
        self.corner = free_angle > math.pi - 1e-6
        self.pocket_exit = _pockets(nbr)
        from scipy.sparse import coo_matrix
        from scipy.sparse.csgraph import connected_components

        t, k = np.nonzero(nbr >= 0)
        m = len(tri)
        graph = coo_matrix((np.ones(len(t)), (t, nbr[t, k])), shape=(m, m))
        _, self.component = connected_components(graph, directed=False)
        lo, hi = p.min(axis=1), p.max(axis=1)
        self._grid = box_grid(np.column_stack([lo, hi]))
        self._table = None

    def __len__(self):
        return len(self.triangles)

    # -- point location ------------------------------------------------------------------

    def locate(self, point, tolerance: float | None = None) -> np.ndarray:
        """Triangles that hold ``point`` within ``tolerance`` [m] (several on an edge or a
        vertex; none outside the free space)."""
        tol = self.tolerance if tolerance is None else float(tolerance)
        q = np.asarray(point, dtype=float).reshape(1, 2)
        _, cand = self._grid.points(q)
        cand = np.unique(cand)
        if cand.size == 0:
            return cand
        p = self.vertices[self.triangles[cand]]
        e = p[:, [1, 2, 0]] - p
        ln = np.hypot(e[..., 0], e[..., 1])
        d = (e[..., 0] * (q[0, 1] - p[..., 1]) - e[..., 1] * (q[0, 0] - p[..., 0])) / \
            np.maximum(ln, 1e-300)
        return cand[np.all(d >= -tol, axis=1)]

    # -- queries -------------------------------------------------------------------------

    def _tables(self):
        """One row per triangle ``t`` and edge ``j`` entered by (row ``3 t + j``), all the
        search reads there in one gather: the coordinates ``xx, xy, yx, yy, px, py`` of the
        edge's ends ``x``, ``y`` (left, right as seen entering) and of the vertex ``p``
        opposite; the ids of ``x`` and ``y``; the triangles across the far edges ``x -> p``
        and ``p -> y`` (-1: a wall) and those edges' indices there; whether ``x`` and ``y``
        are corners; whether crossing each far edge enters a pocket. Shape (3m, 16)."""
        if self._table is None:
            m = len(self.triangles)
            t = np.repeat(np.arange(m), 3)
            j = np.tile(np.arange(3), m)
            jn, jp = (j + 1) % 3, (j + 2) % 3
            tri = self.triangles
            x, y, p = tri[t, j], tri[t, jn], tri[t, jp]
            n_left, n_right = self.neighbours[t, jp], self.neighbours[t, jn]
            m_left, m_right = self.neighbour_edge[t, jp], self.neighbour_edge[t, jn]

            def pocket(n, k):
                return (n >= 0) & (self.pocket_exit[np.maximum(n, 0)] == k)

            v = self.vertices
            table = np.empty((3 * m, 16))
            for k, column in enumerate((v[x, 0], v[x, 1], v[y, 0], v[y, 1], v[p, 0], v[p, 1],
                                        x, y, n_left, n_right, m_left, m_right,
                                        self.corner[x], self.corner[y],
                                        pocket(n_left, m_left), pocket(n_right, m_right))):
                table[:, k] = column
            self._table = table
        return self._table

    def contains_box(self, lo_hi) -> bool:
        """Whether a box ``(xmin, ymin, xmax, ymax)`` [m] lies inside the mesh's box."""
        b = np.asarray(lo_hi, dtype=float)
        return bool(b[0] >= self.box[0] and b[1] >= self.box[1] and b[2] <= self.box[2]
                    and b[3] <= self.box[3])

    def path(self, start, goal, time_limit: float | None = None, *,
             kernel: str | None = None) -> MeshPath:
        """Shortest path from ``start`` to ``goal`` inside the box, among the polygons.

        Parameters
        ----------
        start, goal : array_like, shape (2,)
            Ends [m]: in the free space, or on a building's boundary (within the tolerance).
        time_limit : float, optional
            Give up after this many seconds [s].
        kernel : {"auto", "numba", "numpy"}, optional
            The search's implementation: a scalar A* compiled with numba (the ``fast``
            extra; :mod:`._polyanya_numba`), or numpy waves (:class:`_Search`); the same
            lengths. ``"auto"``: numba when it is installed and the mesh has at least
            :data:`COMPILED_MIN_TRIANGLES`. By default :data:`KERNEL`.

        Returns
        -------
        MeshPath
            ``success`` False, with the reason, when an end is inside a building or outside
            the box, when the goal cannot be reached, or on the time limit.
        """
        t0 = time.perf_counter()
        s = np.asarray(start, dtype=float).reshape(2)
        g = np.asarray(goal, dtype=float).reshape(2)
        if not (np.all(np.isfinite(s)) and np.all(np.isfinite(g))):
            raise ValueError("start, goal: must be finite")
        kernel = KERNEL if kernel is None else kernel
        if kernel not in ("auto", "numba", "numpy"):
            raise ValueError(f"kernel: expected 'auto', 'numba' or 'numpy', not {kernel!r}")
        if kernel == "numba" and not numba_available():
            raise ValueError("kernel: 'numba' needs numba (pip install doc-aero[fast])")
        compiled = kernel == "numba" or (kernel == "auto" and len(self) >= COMPILED_MIN_TRIANGLES
                                         and numba_available())

        def fail(message, status=PlanStatus.NO_PATH):
            return MeshPath(False, message, np.empty((0, 2)),
                            planning_time=time.perf_counter() - t0, status=status)

        for name, q in (("start", s), ("goal", g)):
            inside = self.polygons.containing(q)
            if inside.size:
                return fail(f"the {name} lies inside {self.polygons.names[int(inside[0])]}",
                            PlanStatus.END_INSIDE)
            b, tol = self.box, self.tolerance
            if not (b[0] - tol <= q[0] <= b[2] + tol and b[1] - tol <= q[1] <= b[3] + tol):
                return fail(f"the {name} lies outside the mesh's box")
        s_tris, g_tris = self.locate(s), self.locate(g)
        for name, tris in (("start", s_tris), ("goal", g_tris)):
            if tris.size == 0:
                return fail(f"the {name} is in no triangle of the free space (inside a building "
                            "by less than the tolerance?)", PlanStatus.END_INSIDE)
        if np.array_equal(s, g):
            return MeshPath(True, "the start is the goal", np.array([s, g]), 0.0, exact=True,
                            planning_time=time.perf_counter() - t0)
        if not np.intersect1d(self.component[s_tris], self.component[g_tris]).size:
            return fail(MESSAGES[PlanStatus.WALLED_IN], PlanStatus.WALLED_IN)
        search = self._compiled_search if compiled else self._search
        # The time limit runs from here: choosing the kernel may import numba (0.5 s), and
        # the compiled search leaves out its own first load (see _polyanya_numba.search).
        found = search(s, g, s_tris.tolist(), g_tris.tolist(), time_limit,
                       time.perf_counter())
        if isinstance(found, PlanStatus):
            return fail(f"the navigation-mesh search gave up after {time_limit:g} s"
                        if found is PlanStatus.TIME_LIMIT else MESSAGES[found], found)
        wp, expanded, generated = found
        length = path_length(wp)
        exact = self.contains_box(ellipse_box(s, g, length))
        note = "" if exact else " (inside the box; a shorter path might leave it)"
        return MeshPath(True, f"exact shortest path on the navigation mesh{note} "
                        f"({expanded} nodes expanded, {len(wp) - 2} turns)", wp, length,
                        exact=exact, expanded=expanded, generated=generated,
                        planning_time=time.perf_counter() - t0)

    def _search(self, s, g, s_tris, g_tris, time_limit, t0):
        """Polyanya's search: ``(waypoints, expanded, generated)``, or the status it ended
        with (walled in, or the time limit)."""
        return _Search(self, s, g, s_tris, g_tris).run(time_limit, t0)

    def _compiled_search(self, s, g, s_tris, g_tris, time_limit, t0):
        """The same search as :meth:`_search`, one node at a time in A*'s order, compiled
        (:func:`._polyanya_numba.search`)."""
        from . import _polyanya_numba

        prep = _Search(self, s, g, s_tris, g_tris)  # the goal's pockets, the start's corners
        found = _polyanya_numba.search(
            prep.TAB, prep.VX, prep.VY, prep.TV, prep.NB, prep.NE, prep.PX, prep.keep,
            prep.goal_mask, prep.best_root, s, g, prep.s_tris, eps=prep.eps, slack=ROOT_SLACK,
            deadline=None if time_limit is None else t0 + time_limit,
            clock=time.perf_counter)
        if found is None:
            return PlanStatus.WALLED_IN
        if isinstance(found, str):
            return PlanStatus.TIME_LIMIT
        return found


# -- the search ------------------------------------------------------------------------------

# Rows of a node array (one column per node): the estimate f = g + h, the cost g of the
# root, the root (an index into the roots), the interval's ends a and b (as seen from the root:
# a on the left), whether each end is the edge's end vertex, the triangle looked into and the
# edge entered by; whether it is a full node (its root on that edge, or inside the triangle, the
# start: it sees all of it).
_F, _G, _R, _AX, _AY, _BX, _BY, _AV, _BV, _T, _J, _FULL = range(12)
_ROWS = 12
_NEXT_EDGE = np.array([1, 2, 0])


def _through(rx, ry, ax, ay, bx, by, tx, ty, bend=False):
    """Length of the shortest path from the root ``r`` through a point of the segment
    ``[a, b]`` to ``t`` (the paper's heuristic: ``t`` mirrored in the segment's line when on
    the root's side); with ``bend``, also where it bends: 0 not at all, 1 at ``a``, 2 at ``b``
    (call under ``np.errstate(divide="ignore", invalid="ignore")``)."""
    ex, ey = bx - ax, by - ay
    rxa, rya = rx - ax, ry - ay
    txa, tya = tx - ax, ty - ay
    e2 = ex * ex + ey * ey
    cr = ex * rya - ey * rxa
    ct = ex * tya - ey * txa
    gx = np.full(len(ex), float(tx)) if np.ndim(tx) == 0 else np.array(tx, dtype=float)
    gy = np.full(len(ex), float(ty)) if np.ndim(ty) == 0 else np.array(ty, dtype=float)
    mirror = cr * ct > 0
    if mirror.any():
        k = 2.0 * ct[mirror] / e2[mirror]
        gx[mirror] += k * ey[mirror]
        gy[mirror] -= k * ex[mirror]
        ct[mirror] = -ct[mirror]
    u = cr / (cr - ct)
    dgx, dgy = gx - rx, gy - ry
    w = ((rxa + u * dgx) * ex + (rya + u * dgy) * ey) / e2
    out = np.sqrt(dgx * dgx + dgy * dgy)
    at_a = ~(w >= 0)  # also a point interval (w is nan)
    if at_a.any():
        out[at_a] = np.sqrt(rxa[at_a] ** 2 + rya[at_a] ** 2) + np.sqrt(txa[at_a] ** 2
                                                                     + tya[at_a] ** 2)
    at_b = w > 1
    if at_b.any():
        rb2 = (rx - bx)[at_b] ** 2 + (ry - by)[at_b] ** 2
        tb2 = (tx - bx)[at_b] ** 2 + (ty - by)[at_b] ** 2
        out[at_b] = np.sqrt(rb2) + np.sqrt(tb2)
    if not bend:
        return out
    return out, np.where(at_a, 1, np.where(at_b, 2, 0))


class _Search:
    """One query: Polyanya's search, a batch of nodes at a time, as numpy arrays.

    The open nodes are expanded in *waves*. A wave takes every open node whose estimate ``f``
    is below its bound and expands them all together, one step at a time (each step expands
    the whole frontier: breadth first inside the bound), keeping the successors at or above
    the bound for a later wave. When the wave ends with the goal reached at a cost within the
    bound, every node that could lead to a shorter path has been expanded, and the path is
    the shortest; otherwise the next wave's bound has an excess over the straight distance
    :attr:`growth` times larger. The first excess is :attr:`first_slack` of the straight
    distance, at least :attr:`min_slack`.

    Inside a wave the order is not A*'s, so a corner may be reached first at a higher cost;
    the nodes from that root are then pruned at their next step, once the cheaper way is
    known (root-level pruning), so the answer does not depend on the order, only the work.
    Most nodes have one successor (their cone crosses the triangle to a single far edge, with
    no corner to turn round): :meth:`_pass` moves those on by up to :attr:`passes` triangles
    in a step, with their estimate kept (a lower bound still, as it only grows on the way).
    """

    #: The first wave's bound over the straight distance, relative to it.
    first_slack = 2e-3
    #: ... and at least this [m].
    min_slack = 10.0
    #: Each next wave's bound over the straight distance, relative to the last one's.
    growth = 1.5
    #: Triangles a node passes through in one step, at most, where it does not split.
    passes = 3

    def __init__(self, mesh: NavMesh, s, g, s_tris, g_tris):
        self.eps = GEOMETRIC_TOLERANCE
        v = mesh.vertices
        self.VX, self.VY = v[:, 0].copy(), v[:, 1].copy()
        self.TV = mesh.triangles.ravel()
        self.NB = mesh.neighbours.ravel()
        self.NE = mesh.neighbour_edge.ravel()
        self.PX = mesh.pocket_exit
        self.CORNER = mesh.corner
        self.TAB = mesh._tables()
        m = len(mesh.triangles)
        self.tx, self.ty = float(g[0]), float(g[1])
        self.goal_mask = np.zeros(m, dtype=bool)
        self.goal_mask[g_tris] = True
        # Pockets holding the goal stay open: the chain of exits from each goal triangle.
        self.keep = np.zeros(m, dtype=bool)
        for t in g_tris:
            while self.PX[t] >= 0 and not self.keep[t]:
                self.keep[t] = True
                if self.PX[t] == 3:
                    break
                t = int(self.NB[3 * t + self.PX[t]])
        self.seen_start = np.zeros(m, dtype=bool)
        # Roots: coordinates, vertex (-1: the start), parent root, cost from the start.
        cap = 4096
        self.n_roots = 1
        self.RX, self.RY, self.RG = np.zeros(cap), np.zeros(cap), np.zeros(cap)
        self.RV, self.RP = np.full(cap, -1, dtype=np.int64), np.full(cap, -1, dtype=np.int64)
        self.RX[0], self.RY[0] = s
        self.best_root = np.full(len(v), np.inf)
        corners = self.TV.reshape(-1, 3)[s_tris].ravel()
        at_start = corners[(self.VX[corners] == s[0]) & (self.VY[corners] == s[1])]
        self.best_root[at_start] = 0.0  # the start on a corner: nothing reaches it cheaper
        self.best_goal = math.inf
        self.goal_via: tuple[int, float | None, float | None] | None = None
        self.s_tris = list(s_tris)
        self.s, self.g = s, g

    # -- bookkeeping ---------------------------------------------------------------------

    def _add_roots(self, v, parent, cost):
        k = len(v)
        if self.n_roots + k > len(self.RX):
            cap = max(2 * len(self.RX), self.n_roots + k)
            for name in ("RX", "RY", "RG", "RV", "RP"):
                old = getattr(self, name)
                new = np.full(cap, -1, dtype=old.dtype) if old.dtype.kind == "i" \
                    else np.zeros(cap)
                new[:self.n_roots] = old[:self.n_roots]
                setattr(self, name, new)
        idx = np.arange(self.n_roots, self.n_roots + k)
        self.RX[idx], self.RY[idx] = self.VX[v], self.VY[v]
        self.RV[idx], self.RP[idx], self.RG[idx] = v, parent, cost
        self.n_roots += k
        return idx

    def _reach(self, cost, ri, vx=None, vy=None):
        """Paths to the goal of these costs, from these roots (bending at ``v`` on the way
        when given)."""
        if cost.size == 0:
            return
        i = int(np.argmin(cost))
        if cost[i] < self.best_goal:
            self.best_goal = float(cost[i])
            self.goal_via = (int(ri[i]), None if vx is None else float(vx[i]),
                             None if vy is None else float(vy[i]))

    def _turn(self, v, parent, cost):
        """New roots at corners ``v`` reached at ``cost``, except where the corner was reached
        more cheaply before: the positions kept and their root indices."""
        np.minimum.at(self.best_root, v, cost)
        ok = cost <= self.best_root[v] * (1.0 + ROOT_SLACK) + self.eps
        return ok, self._add_roots(v[ok], parent[ok], cost[ok])

    # -- one step ------------------------------------------------------------------------

    def step(self, nodes):
        """Expand a batch of nodes: their successors (a node array) and how many were
        expanded (not pruned).

        Nodes whose cone passes through the triangle to a single far edge without turning
        (most of them) are first moved on by :meth:`_pass`, up to :attr:`passes` triangles,
        and keep their estimate (still a lower bound: it only grows along the way); the
        others are expanded in full.
        """
        ri = nodes[_R].astype(np.int64)
        rv = self.RV[ri]
        ok = (rv < 0) | (nodes[_G] <= self.best_root[np.maximum(rv, 0)]
                         * (1.0 + ROOT_SLACK) + self.eps)
        if not ok.all():
            nodes, ri = nodes[:, ok], ri[ok]
        done = nodes.shape[1]
        specs: list[tuple] = []
        blocks: list[np.ndarray] = []
        full = nodes[_FULL] > 0
        with np.errstate(divide="ignore", invalid="ignore"):
            if full.any():
                self._expand_full(nodes[:, full], ri[full], specs)
                cone, cone_ri = nodes[:, ~full], ri[~full]
            else:
                cone, cone_ri = nodes, ri
            stuck, stuck_ri = [], []
            for _ in range(self.passes):
                if cone.shape[1] == 0:
                    break
                moved, cone, cone_ri, rest = self._pass(cone, cone_ri)
                stuck.append(cone[:, rest])
                stuck_ri.append(cone_ri[rest])
                cone, cone_ri = moved, moved[_R].astype(np.int64)
                done += cone.shape[1]
            if cone.shape[1]:
                blocks.append(cone)  # on again at the next step
            if stuck:
                cone = np.concatenate(stuck, axis=1) if len(stuck) > 1 else stuck[0]
                if cone.shape[1]:
                    self._expand_cone(cone, np.concatenate(stuck_ri), specs, blocks)
            if specs:
                blocks.append(self._emit(specs))
        out = blocks[0] if len(blocks) == 1 else np.concatenate(blocks, axis=1) if blocks \
            else np.empty((_ROWS, 0))
        return out[:, out[_F] < self.best_goal], done

    def _pass(self, nodes, ri):
        """Move on the nodes whose cone leaves the triangle through one far edge, with no
        corner to turn round and no goal inside (what :meth:`_expand_cone` would give them,
        for less): ``(moved, nodes, ri, rest)``, ``rest`` marking the others."""
        eps = self.eps
        t = nodes[_T].astype(np.int64)
        c = np.ascontiguousarray(self.TAB[3 * t + nodes[_J].astype(np.int64)].T)
        rx, ry = self.RX[ri], self.RY[ri]
        dax, day = nodes[_AX] - rx, nodes[_AY] - ry
        dbx, dby = nodes[_BX] - rx, nodes[_BY] - ry
        ila = 1.0 / np.sqrt(dax * dax + day * day)
        ilb = 1.0 / np.sqrt(dbx * dbx + dby * dby)
        qx, qy = c[4] - rx, c[5] - ry
        sap = (dax * qy - day * qx) * ila
        sbp = (dbx * qy - dby * qx) * ilb
        av, bv = nodes[_AV] > 0, nodes[_BV] > 0
        right = (sap > eps) & (sbp > eps) & ~(av & (c[12] > 0))
        left = (sap < -eps) & (sbp < -eps) & ~(bv & (c[13] > 0))
        n = np.where(right, c[9], c[8])
        pocket = np.where(right, c[15], c[14]) > 0
        lean = (right | left) & (n >= 0) & ~self.goal_mask[t]
        i = np.nonzero(lean)[0]
        n = n[i].astype(np.int64)
        m = np.where(right[i], c[11, i], c[10, i]).astype(np.int64)
        pocket = pocket[i]
        if pocket.any():
            pocket[pocket] = ~self.keep[n[pocket]]
            i, n, m = i[~pocket], n[~pocket], m[~pocket]
        r = right[i]
        # The exit edge w -> u: p -> y on the right, x -> p on the left.
        wx = np.where(r, c[4, i], c[0, i])
        wy = np.where(r, c[5, i], c[1, i])
        ux = np.where(r, c[2, i], c[4, i])
        uy = np.where(r, c[3, i], c[5, i])
        rxi, ryi = rx[i], ry[i]
        ex, ey = ux - wx, uy - wy
        le = np.sqrt(ex * ex + ey * ey)
        dax, day, dbx, dby, ila, ilb = dax[i], day[i], dbx[i], dby[i], ila[i], ilb[i]
        w_x, w_y, u_x, u_y = wx - rxi, wy - ryi, ux - rxi, uy - ryi
        saw = (dax * w_y - day * w_x) * ila
        sau = (dax * u_y - day * u_x) * ila
        sbw = (dbx * w_y - dby * w_x) * ilb
        sbu = (dbx * u_y - dby * u_x) * ilb
        saw[~r & av[i]] = 0.0  # a at x: on its ray exactly
        sbu[r & bv[i]] = 0.0  # b at y
        lo = saw / (saw - sau)
        hi = sbw / (sbw - sbu)
        cut = np.stack([lo, hi])
        cut[cut * le <= eps] = 0.0
        cut[(1.0 - cut) * le <= eps] = 1.0
        lo, hi = cut
        point = (nodes[_AX, i] == nodes[_BX, i]) & (nodes[_AY, i] == nodes[_BY, i])
        fine = ((lo < hi) | (point & (lo == hi))) & \
            (ex * (ryi - wy) - ey * (rxi - wx) <= -eps * le)
        if not fine.all():
            i, n, m, wx, wy, ux, uy, ex, ey, lo, hi = (
                a[fine] for a in (i, n, m, wx, wy, ux, uy, ex, ey, lo, hi))
        rest = np.ones(len(t), dtype=bool)
        rest[i] = False
        moved = nodes[:, i]
        ax, ay = wx + lo * ex, wy + lo * ey
        bx, by = wx + hi * ex, wy + hi * ey
        a_end, b_end = lo >= 1, hi >= 1  # exactly the vertex, not w + 1 * (u - w)
        ax[a_end], ay[a_end] = ux[a_end], uy[a_end]
        bx[b_end], by[b_end] = ux[b_end], uy[b_end]
        moved[_AX], moved[_AY], moved[_BX], moved[_BY] = ax, ay, bx, by
        moved[_AV] = lo <= 0
        moved[_BV] = b_end
        moved[_T] = n
        moved[_J] = m
        return moved, nodes, ri, rest

    def _expand_full(self, nodes, ri, specs):
        """Nodes whose root sees all of the triangle: every other edge, whole."""
        t = nodes[_T].astype(np.int64)
        m = nodes[_J].astype(np.int64)
        g = nodes[_G]
        start = ri == 0
        if start.any():  # the start's triangles (and fans round it) once each
            keep = ~start
            idx = np.nonzero(start)[0]
            _, first = np.unique(t[idx], return_index=True)
            idx = idx[first]
            idx = idx[~self.seen_start[t[idx]]]
            self.seen_start[t[idx]] = True
            keep[idx] = True
            t, m, g, ri = t[keep], m[keep], g[keep], ri[keep]
        rx, ry = self.RX[ri], self.RY[ri]
        at_goal = self.goal_mask[t]
        if at_goal.any():
            self._reach(g[at_goal] + np.sqrt((self.tx - rx[at_goal]) ** 2
                                             + (self.ty - ry[at_goal]) ** 2), ri[at_goal])
        zeros, ones = np.zeros(len(t)), np.ones(len(t))
        for k in (0, 1, 2):
            sel = m != k
            specs.append((g[sel], ri[sel], rx[sel], ry[sel], t[sel],
                          np.full(int(sel.sum()), k), zeros[sel], ones[sel]))

    def _expand_cone(self, nodes, ri, specs, blocks):
        """Nodes looking from the root through an interval: project it through the triangle
        (observable successors, straight into ``blocks``), and turn round its ends where they
        are corners (into ``specs``)."""
        eps = self.eps
        g = nodes[_G]
        av, bv = nodes[_AV] > 0, nodes[_BV] > 0
        t = nodes[_T].astype(np.int64)
        j = nodes[_J].astype(np.int64)
        rx, ry = self.RX[ri], self.RY[ri]
        c = np.ascontiguousarray(self.TAB[3 * t + j].T)  # see NavMesh._tables
        x, y = c[6].astype(np.int64), c[7].astype(np.int64)
        at_goal = self.goal_mask[t]
        if at_goal.any():
            i = np.nonzero(at_goal)[0]
            ax, ay, bx, by = nodes[_AX:_BY + 1, i]
            h, bend = _through(rx[i], ry[i], ax, ay, bx, by, self.tx, self.ty, bend=True)
            cost = g[i] + h
            for b, qx, qy in ((0, None, None), (1, ax, ay), (2, bx, by)):
                sel = bend == b
                if sel.any():
                    self._reach(cost[sel], ri[i][sel], None if qx is None else qx[sel],
                                None if qy is None else qy[sel])
        # Signed distances (> 0: to the left) of x, p, y from the rays r -> a, r -> b.
        dx = nodes[[_AX, _BX]] - rx
        dy = nodes[[_AY, _BY]] - ry
        inv = 1.0 / np.sqrt(dx * dx + dy * dy)
        qx = c[[0, 4, 2]] - rx
        qy = c[[1, 5, 3]] - ry
        s = (dx[:, None] * qy[None] - dy[:, None] * qx[None]) * inv[:, None]  # (ray, vertex)
        s[0, 0, av] = 0.0  # a at x, b at y: exactly on their rays
        s[1, 2, bv] = 0.0
        sap, sbp = s[0, 1], s[1, 1]
        # Where each ray crosses the lines of the far edges x -> p and p -> y (parameters
        # from x, from p), snapped onto their ends.
        ex = c[[4, 2]] - c[[0, 4]]
        ey = c[[5, 3]] - c[[1, 5]]
        length = np.sqrt(ex * ex + ey * ey)
        cut = s[:, 0:2] / (s[:, 0:2] - s[:, 1:3])  # (ray, edge)
        cut[cut * length <= eps] = 0.0
        cut[(1.0 - cut) * length <= eps] = 1.0
        a_left, b_left, a_right, b_right = cut[0, 0], cut[1, 0], cut[0, 1], cut[1, 1]
        a_left[~(sap < -eps)] = 1.0
        b_left[~(sbp < -eps)] = 1.0
        a_right[~(sap > eps)] = 0.0
        b_right[~(sbp > eps)] = 0.0
        point = (nodes[_AX] == nodes[_BX]) & (nodes[_AY] == nodes[_BY])
        left = (sap <= eps) & ((a_left < b_left) | (point & (a_left == b_left)))
        right = (sbp >= -eps) & ((a_right < b_right) | (point & (a_right == b_right)))
        self._cone(blocks, specs, np.stack([left, right]), g, ri, rx, ry, t, j, c,
                   cut[:, :, :], length)
        jn = _NEXT_EDGE[j]
        jp = _NEXT_EDGE[jn]
        # p seen along a single ray: passed on as a point, on both sides.
        only_p = ~point & (sap <= eps) & (sbp >= -eps) & ~((left & (b_left == 1.0))
                                                          | (right & (a_right == 0.0)))
        if only_p.any():
            k = int(only_p.sum())
            ones, zeros = np.ones(k), np.zeros(k)
            for edge, at_p in ((jp, ones), (jn, zeros)):
                specs.append((g[only_p], ri[only_p], rx[only_p], ry[only_p], t[only_p],
                              edge[only_p], at_p, at_p))
        # Behind an end that is a corner, where the ray to it passes into the triangle: the
        # fan round the corner, and the part of the far edge the ray leaves out.
        turn_a = av & (sap >= -eps) & (c[12] > 0)
        turn_b = bv & (sbp <= eps) & (c[13] > 0)
        if turn_a.any() or turn_b.any():
            ia, ib = np.nonzero(turn_a)[0], np.nonzero(turn_b)[0]
            v = np.concatenate([x[ia], y[ib]])
            cost = np.concatenate([g[ia] + np.sqrt(qx[0, ia] ** 2 + qy[0, ia] ** 2),
                                   g[ib] + np.sqrt(qx[2, ib] ** 2 + qy[2, ib] ** 2)])
            ok, new = self._turn(v, np.concatenate([ri[ia], ri[ib]]), cost)
            na = int(ok[:len(ia)].sum())
            for rows, roots, fan, other, lo, hi in (
                    (ia[ok[:len(ia)]], new[:na], jp, jn, None, a_right),
                    (ib[ok[len(ia):]], new[na:], jn, jp, b_left, None)):
                if rows.size == 0:
                    continue
                gg = self.RG[roots]
                vx, vy = self.RX[roots], self.RY[roots]
                tt = t[rows]
                k = len(rows)
                specs.append((gg, roots, vx, vy, tt, fan[rows], np.zeros(k), np.ones(k)))
                lo_r = np.zeros(k) if lo is None else lo[rows]
                hi_r = np.ones(k) if hi is None else hi[rows]
                part = lo_r < hi_r
                if part.any():
                    specs.append((gg[part], roots[part], vx[part], vy[part], tt[part],
                                  other[rows][part], lo_r[part], hi_r[part]))

    #: Rows of the far edges' ends in the coordinate table: left x -> p, right p -> y.
    _W_ROW = np.array([0, 4])
    _U_ROW = np.array([4, 2])

    def _cone(self, blocks, specs, sel, g, ri, rx, ry, t, j, c, cut, length):
        """The observable successors: through ``[cut[0, e], cut[1, e]]`` of far edge ``e``
        (0: left, 1: right) where ``sel[e]``; those whose root lies on the edge's line go the
        general way (:meth:`_emit`)."""
        sel &= c[8:10] >= 0
        side, i = np.nonzero(sel)
        if i.size == 0:
            return
        n, m = c[8 + side, i].astype(np.int64), c[10 + side, i].astype(np.int64)
        pocket = c[14 + side, i] > 0
        if pocket.any():
            pocket[pocket] = ~self.keep[n[pocket]]
            side, i, n, m = side[~pocket], i[~pocket], n[~pocket], m[~pocket]
        w_row, u_row = self._W_ROW[side], self._U_ROW[side]
        wx, wy, ux, uy = c[w_row, i], c[w_row + 1, i], c[u_row, i], c[u_row + 1, i]
        rxi, ryi = rx[i], ry[i]
        ex, ey = ux - wx, uy - wy
        on_line = ex * (ryi - wy) - ey * (rxi - wx) > -self.eps * length[side, i]
        lo, hi = cut[0, side, i], cut[1, side, i]
        if on_line.any():
            o = i[on_line]
            specs.append((g[o], ri[o], rxi[on_line], ryi[on_line], t[o],
                          (j[o] + 2 - side[on_line]) % 3, lo[on_line], hi[on_line]))
            off = ~on_line
            i, n, m, wx, wy, ux, uy, rxi, ryi, ex, ey, lo, hi = (
                a[off] for a in (i, n, m, wx, wy, ux, uy, rxi, ryi, ex, ey, lo, hi))
        ax, ay = wx + lo * ex, wy + lo * ey
        bx, by = wx + hi * ex, wy + hi * ey
        a_end, b_end = lo >= 1, hi >= 1  # exactly the vertex, not w + 1 * (u - w)
        ax[a_end], ay[a_end] = ux[a_end], uy[a_end]
        bx[b_end], by[b_end] = ux[b_end], uy[b_end]
        gi = g[i]
        f = gi + _through(rxi, ryi, ax, ay, bx, by, self.tx, self.ty)
        blocks.append(np.stack([f, gi, ri[i].astype(float), ax, ay, bx, by, lo <= 0, b_end,
                                n.astype(float), m.astype(float), np.zeros(len(i))]))

    def _emit(self, specs):
        """The nodes looking from root ``r`` through ``[lo, hi]`` of edge ``k`` of triangle
        ``t`` (parameters from the edge's left end as seen from ``t``) into the triangle
        beyond: full nodes where the root lies on that edge, none where it lies on the edge's
        line outside it, in a wall, or in a pocket without the goal."""
        if not specs:
            return np.empty((_ROWS, 0))
        if len(specs) == 1:
            g, ri, rx, ry, t, k, lo, hi = specs[0]
        else:
            g, ri, rx, ry, t, k, lo, hi = (np.concatenate(c) for c in zip(*specs))
        e = 3 * t + k
        n = self.NB[e]
        ok = n >= 0
        n_ok = n[ok]
        m_ok = self.NE[e[ok]]
        ok[ok] = (self.PX[n_ok] != m_ok) | self.keep[n_ok]
        g, ri, rx, ry, t, k, lo, hi, e, n = (a[ok] for a in (g, ri, rx, ry, t, k, lo, hi, e, n))
        m = self.NE[e]
        eps = self.eps
        u = self.TV[e]
        w = self.TV[3 * t + _NEXT_EDGE[k]]
        wx, wy = self.VX[w], self.VY[w]
        ux, uy = self.VX[u], self.VY[u]
        ex, ey = ux - wx, uy - wy
        ile = 1.0 / np.sqrt(ex * ex + ey * ey)
        d = (ex * (ry - wy) - ey * (rx - wx)) * ile
        cone = d <= -eps
        c = np.nonzero(cone)[0]
        nc = len(c)
        along = ((rx - wx) * ex + (ry - wy) * ey) * ile  # of the root along the edge
        f = np.nonzero(~cone & (d < eps) & (along >= -eps) & (along * ile <= 1.0 + eps * ile))[0]
        out = np.empty((_ROWS, nc + len(f)))
        if nc:
            tl, th = lo[c], hi[c]
            wxc, wyc, uxc, uyc, exc, eyc = wx[c], wy[c], ux[c], uy[c], ex[c], ey[c]
            a_x = np.where(tl <= 0, wxc, np.where(tl >= 1, uxc, wxc + tl * exc))
            a_y = np.where(tl <= 0, wyc, np.where(tl >= 1, uyc, wyc + tl * eyc))
            b_x = np.where(th >= 1, uxc, np.where(th <= 0, wxc, wxc + th * exc))
            b_y = np.where(th >= 1, uyc, np.where(th <= 0, wyc, wyc + th * eyc))
            gc = g[c]
            block = out[:, :nc]
            block[_F] = gc + _through(rx[c], ry[c], a_x, a_y, b_x, b_y, self.tx, self.ty)
            block[_G] = gc
            block[_R] = ri[c]
            block[_AX], block[_AY], block[_BX], block[_BY] = a_x, a_y, b_x, b_y
            block[_AV] = tl <= 0
            block[_BV] = th >= 1
            block[_T] = n[c]
            block[_J] = m[c]
            block[_FULL] = 0.0
        if len(f):
            block = out[:, nc:]
            block[:] = 0.0
            block[_F] = g[f] + np.sqrt((self.tx - rx[f]) ** 2 + (self.ty - ry[f]) ** 2)
            block[_G] = g[f]
            block[_R] = ri[f]
            block[_T] = n[f]
            block[_J] = m[f]
            block[_FULL] = 1.0
        return out

    # -- the order -----------------------------------------------------------------------

    def run(self, time_limit, t0):
        """The search: ``(waypoints, expanded, generated)``, or the status it ended with."""
        direct = math.hypot(self.tx - self.s[0], self.ty - self.s[1])
        first = np.zeros((_ROWS, len(self.s_tris)))
        first[_T] = self.s_tris
        first[_J] = -1
        first[_FULL] = 1.0
        first[_F] = direct
        slack = max(self.first_slack * direct, self.min_slack)
        pool = [first]
        expanded = generated = 0
        while True:
            nodes = np.concatenate(pool, axis=1) if len(pool) > 1 else pool[0]
            nodes = nodes[:, nodes[_F] < self.best_goal]
            if nodes.shape[1] == 0:
                break
            lowest = float(nodes[_F].min())
            if lowest >= direct + slack:
                slack = self.growth * (lowest - direct) + 1e-9 * direct
            bound = direct + slack
            now = nodes[_F] < bound
            pool = [nodes[:, ~now]]
            active = nodes[:, now]
            while active.shape[1]:
                if time_limit is not None and time.perf_counter() - t0 > time_limit:
                    return PlanStatus.TIME_LIMIT
                succ, done = self.step(active)
                expanded += done
                generated += succ.shape[1]
                now = succ[_F] < min(bound, self.best_goal)
                active = succ[:, now]
                if not now.all():
                    pool.append(succ[:, ~now])
            if self.best_goal <= bound:
                break  # every node that could lead to a shorter path has been expanded
            slack *= self.growth
        if self.goal_via is None:
            return PlanStatus.WALLED_IN
        ri, vx, vy = self.goal_via
        pts = [(self.tx, self.ty)]
        if vx is not None and vy is not None:
            pts.append((vx, vy))
        while ri >= 0:
            pts.append((float(self.RX[ri]), float(self.RY[ri])))
            ri = int(self.RP[ri])
        wp = np.array(pts[::-1], dtype=float)
        wp[0], wp[-1] = self.s, self.g
        return wp, expanded, generated


def polyanya_path(start, goal, polygons: Polygons, *, box=None, time_limit: float | None = None,
                  mesh: NavMesh | None = None, memory_limit: float | None = None
                  ) -> PlanResult:
    """Exact shortest path from ``start`` to ``goal`` among disjoint simple polygons, on a
    navigation mesh (Polyanya): the same contract as
    :func:`~.polygons_wind.polygon_visibility_path`.

    Parameters
    ----------
    start, goal : array_like, shape (2,)
        End points [m], outside every polygon (or on a boundary).
    polygons : Polygons
        Blocking polygons, disjoint, without holes.
    box : array_like, shape (4,), optional
        ``(xmin, ymin, xmax, ymax)`` [m] of the mesh to build; by default the bounding box of
        the polygons and both ends, widened by 5 % of its span plus 100 m.
    time_limit : float, optional
        Give up (``success`` False) after this many seconds of search [s].
    mesh : NavMesh, optional
        A mesh built before from the same polygons (building it is the expensive part: a
        few seconds for a city; a query is then fast). By default the last mesh built for
        these polygons (kept as ``polygons.navigation_mesh``), if any.
    memory_limit : float, optional
        Memory a mesh build may take [bytes]: each build is estimated first
        (:func:`mesh_bytes`) and not started when it would need more (``success`` False, the
        message says how much).

    Returns
    -------
    PlanResult
        ``planner`` is ``"visibility"`` (the exact planner); ``tree_size`` counts the search
        nodes expanded; ``planning_time`` includes building a mesh when one was built here.

    Notes
    -----
    The mesh's box is a wall, so paths leaving it are not considered, and the shortest path
    among the polygons could in principle leave any finite box. It cannot when the box holds
    the ellipse with foci at the ends and major axis the found length (every path that short
    lies in it): that is checked, and the box is widened to hold the ellipse and the search
    run again until it does, so the answer is exact in the plane. Likewise a goal walled in
    inside a box that cuts polygons is searched again in a box holding them all.
    """
    t0 = time.perf_counter()
    s = np.asarray(start, dtype=float).reshape(2)
    g = np.asarray(goal, dtype=float).reshape(2)
    if mesh is not None and mesh.polygons is not polygons and (
            len(mesh.polygons) != len(polygons)
            or not np.array_equal(mesh.polygons.vertices, polygons.vertices)):
        raise ValueError("mesh: built from other polygons")

    def result(found: MeshPath, built: int) -> PlanResult:
        elapsed = time.perf_counter() - t0
        if not found.success and found.status is PlanStatus.TIME_LIMIT:
            return PlanResult(False, f"the navigation-mesh search gave up after {time_limit:g} s",
                              "visibility", np.empty((0, 2)), tree_size=found.expanded,
                              planning_time=elapsed, status=found.status)
        if not found.success:
            return PlanResult(False, found.message, "visibility", np.empty((0, 2)),
                              tree_size=found.expanded, planning_time=elapsed,
                              status=found.status)
        extra = f"; {built} mesh{'es' if built > 1 else ''} built" if built else ""
        message = found.message + extra
        if found.expanded:  # a search ran
            message = (f"exact shortest path on the navigation mesh (Polyanya; {found.expanded}"
                       f" nodes expanded, {len(found.waypoints) - 2} turns{extra})")
            if not found.exact:
                message += " inside the box (a shorter path might leave it)"
        return PlanResult(True, message, "visibility", found.waypoints, found.length,
                          cost=found.length, optimal_length=found.length, tree_size=found.expanded,
                          planning_time=elapsed)

    if mesh is None:
        mesh = polygons.navigation_mesh
    built = 0
    if len(polygons) == 0 or not polygons.entered(s[None, :], g[None, :]).size:
        if polygons.contains(np.array([s, g])).any():
            bad = "start" if polygons.contains(s)[0] else "goal"
            name = polygons.names[int(polygons.containing(s if bad == "start" else g)[0])]
            return PlanResult(False, f"the {bad} lies inside {name}", "visibility",
                              np.empty((0, 2)), planning_time=time.perf_counter() - t0,
                              status=PlanStatus.END_INSIDE)
        d = float(np.hypot(*(g - s)))
        return PlanResult(True, "the straight line is free", "visibility", np.array([s, g]), d,
                          cost=d, optimal_length=d, tree_size=0,
                          planning_time=time.perf_counter() - t0)
    ends = np.concatenate([np.minimum(s, g) - 1.0, np.maximum(s, g) + 1.0])
    if mesh is None or not mesh.contains_box(ends):
        target = default_box(polygons, s, g) if box is None else _union_box(box, ends)
        if mesh is not None:
            target = _union_box(target, mesh.box)
        too_big = mesh_too_big(polygons, target, memory_limit)
        if too_big:
            return PlanResult(False, too_big, "visibility", np.empty((0, 2)),
                              planning_time=time.perf_counter() - t0,
                              status=PlanStatus.MEMORY_LIMIT)
        mesh = NavMesh(polygons, target)
        polygons.navigation_mesh = mesh
        built += 1
    searched = 0.0  # the time limit bounds the searches, not the mesh builds
    for _ in range(8):
        remaining = None if time_limit is None else max(time_limit - searched, 0.0)
        found = mesh.path(s, g, time_limit=remaining)
        searched += found.planning_time
        if found.success and found.exact:
            return result(found, built)
        if not found.success:
            walled = found.status is PlanStatus.WALLED_IN
            b = polygons.bounds()
            holds_all = bool(np.all((b[:, 0] > mesh.box[0]) & (b[:, 1] > mesh.box[1])
                                    & (b[:, 2] < mesh.box[2]) & (b[:, 3] < mesh.box[3])))
            if not walled or holds_all:
                return result(found, built)
            wider = _union_box(mesh.box, default_box(polygons, s, g))
        else:
            e = ellipse_box(s, g, found.length)
            pad = 0.05 * float(np.max(e[2:] - e[:2])) + 100.0
            wider = _union_box(mesh.box, e + np.array([-pad, -pad, pad, pad]))
        too_big = mesh_too_big(polygons, wider, memory_limit)
        if too_big:
            return PlanResult(False, too_big, "visibility", np.empty((0, 2)),
                              planning_time=time.perf_counter() - t0,
                              status=PlanStatus.MEMORY_LIMIT)
        mesh = NavMesh(polygons, wider)
        polygons.navigation_mesh = mesh
        built += 1
    return result(found, built)


def _union_box(a, b) -> np.ndarray:
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    return np.concatenate([np.minimum(a[:2], b[:2]), np.maximum(a[2:], b[2:])])
