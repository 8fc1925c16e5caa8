"""The package's import rules (issue 27), checked by an ast walk of every module's source: no
module is imported, so the rules hold whatever is installed.

- No import cycles among the package's modules (imports anywhere in a module count, inside
  functions and under ``TYPE_CHECKING`` too; a script's ``if __name__ == "__main__":`` block
  does not), but for the cycles listed in :data:`KNOWN_CYCLES`, each with its owner.
- planning/: the compiled kernels (``*_numba``) import only the jit options and the constants;
  the sampling planners see only the ``Obstacles`` interface, the edge costs, the result and
  the polyline helpers; the exact planners never import the sampling ones (nor plan, the cities
  or the wind); the obstacles import no planner; only ``planning.plan`` imports both families;
  the core imports nothing of the edge (cli, config, sweep, geo, runs).
- No private name crosses a module boundary into, out of or within planning/ (imported, or read
  as an attribute of an imported module; bench/ included): but for :data:`KNOWN_PRIVATE`, names
  of cruise/ that planning/wind.py reads. A private module (``_jit``, ``_*_numba``) is imported
  only from within its own package.
- No private name crosses from one top-level part of the package to another (``cli``,
  ``config``, ``reports``, ``planning``, ``cruise``, a top-level module such as ``runs``), nor
  a module boundary within the edge packages (``cli``, ``config``, ``reports``, ``sweep``):
  but for :data:`KNOWN_PRIVATE` (the cruise/ names above) and :data:`KNOWN_PRIVATE_EDGE`.
- reports/ imports nothing of the CLI or the sweep (both use it); sweep/ imports nothing of the
  CLI (the CLI's ``sweep`` command drives it).
- The old flat layout is gone: no shim module re-exports the moved names (a monkeypatch
  through a re-export would patch the wrong module); nor is ``cli/reports.py`` back.

Each known exception must still occur (a stale entry fails, so that the lists only shrink).
"""

from __future__ import annotations

import ast
from dataclasses import dataclass
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PACKAGE = "docopt_cli"
PLANNING = "docopt_cli.planning"

#: Cycles outside this layout's scope, with the modules' owner: each must still be a cycle.
KNOWN_CYCLES = {
    frozenset({"docopt_cli.cruise.general", "docopt_cli.cruise.integrate",
               "docopt_cli.cruise.solve"}): "cruise/: the general solver and the shooting "
                                            "method call each other (lazily)",
    frozenset({"docopt_cli.checks", "docopt_cli.model"}): "model.py checks a number with "
                                                         "checks.py, which checks models",
}
#: Private names planning/ reads from other packages: (importer, module, name) -> why.
KNOWN_PRIVATE = {
    ("docopt_cli.planning.wind", "docopt_cli.cruise.costate", "_rates"):
        "the DOC rates of a pointwise optimum; cruise/ has no public name for them yet",
    ("docopt_cli.planning.wind", "docopt_cli.cruise.optimality", "_constants"):
        "the solver's constants that optimal_airspeed takes; no public name yet",
}
#: Private names that cross a module boundary within an edge package: (importer, module,
#: name) -> why.
KNOWN_PRIVATE_EDGE = {
    ("docopt_cli.cli.sweep_cmd", "docopt_cli.cli.app", "_fail"):
        "the sweep command reports a failure as the other commands do (cli/ alone)",
}
#: Edge packages: no private name crosses a module boundary within them.
EDGE = ("cli", "config", "reports", "sweep")
#: The flat modules of planning/ before issue 27: none may come back (as a shim or otherwise).
OLD_MODULES = ("geometry", "visibility", "polygons", "polygon_city", "city",
               "polygon_visibility", "polyanya", "route_mesh", "rrt", "roadmap",
               "_tangent_numba", "_segments_numba", "_polyanya_numba")


@dataclass(frozen=True)
class Use:
    """One module's use of another: an import (``name`` the name imported from ``target``, or
    None where the module itself is imported), or a read of ``target.name``."""

    source: str
    target: str
    name: str | None
    line: int


def _modules() -> dict[str, tuple[Path, bool]]:
    """Every module of the package: dotted name -> (path, is a package)."""
    out = {}
    for path in sorted((ROOT / PACKAGE).rglob("*.py")):
        parts = list(path.relative_to(ROOT).with_suffix("").parts)
        is_package = parts[-1] == "__init__"
        if is_package:
            parts = parts[:-1]
        out[".".join(parts)] = (path, is_package)
    return out


MODULES = _modules()


def _owner(name: str) -> str | None:
    """The package module that ``name`` (a dotted path) is or lies in, or None outside it."""
    while name and name not in MODULES:
        name = name.rpartition(".")[0]
    return name or None


def _main_block(node) -> bool:
    test = getattr(node, "test", None)
    return (isinstance(node, ast.If) and isinstance(test, ast.Compare)
            and isinstance(test.left, ast.Name) and test.left.id == "__name__")


def _walk(tree):
    """``ast.walk`` without the ``if __name__ == "__main__":`` blocks."""
    todo = [tree]
    while todo:
        node = todo.pop()
        yield node
        todo.extend(c for c in ast.iter_child_nodes(node) if not _main_block(c))


def uses(source: str, path: Path, is_package: bool) -> list[Use]:
    """The uses of the package's modules in one file (``source`` its dotted name)."""
    tree = ast.parse(path.read_text(), filename=str(path))
    here = source.split(".") if is_package else source.split(".")[:-1]
    out: list[Use] = []
    bound: dict[str, str] = {}  # local name -> the package module it is
    for node in _walk(tree):
        if isinstance(node, ast.Import):
            for alias in node.names:
                target = _owner(alias.name)
                if target is not None:
                    out.append(Use(source, target, None, node.lineno))
                    if alias.asname:
                        bound[alias.asname] = target
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = here[:len(here) - node.level + 1]
                module = ".".join(base + ([node.module] if node.module else []))
            else:
                module = node.module or ""
            if _owner(module) is None:
                continue
            for alias in node.names:
                full = f"{module}.{alias.name}"
                if full in MODULES:
                    out.append(Use(source, full, None, node.lineno))
                    bound[alias.asname or alias.name] = full
                else:
                    out.append(Use(source, _owner(module), alias.name, node.lineno))
    for node in _walk(tree):
        if isinstance(node, ast.Attribute) and isinstance(node.value, ast.Name) \
                and node.value.id in bound:
            out.append(Use(source, bound[node.value.id], node.attr, node.lineno))
    return out


def _package_uses() -> list[Use]:
    return [u for name, (path, pkg) in MODULES.items() for u in uses(name, path, pkg)]


USES = _package_uses()


def _graph() -> dict[str, set[str]]:
    graph: dict[str, set[str]] = {name: set() for name in MODULES}
    for u in USES:
        if u.target != u.source:
            graph[u.source].add(u.target)
    return graph


def cycles(graph: dict[str, set[str]]) -> list[frozenset[str]]:
    """The strongly connected components of more than one module (Tarjan, iterative)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    found = []
    counter = 0
    for root in graph:
        if root in index:
            continue
        work = [(root, iter(sorted(graph[root])))]
        index[root] = low[root] = counter
        counter += 1
        stack.append(root)
        on_stack.add(root)
        while work:
            v, children = work[-1]
            for w in children:
                if w not in index:
                    index[w] = low[w] = counter
                    counter += 1
                    stack.append(w)
                    on_stack.add(w)
                    work.append((w, iter(sorted(graph[w]))))
                    break
                if w in on_stack:
                    low[v] = min(low[v], index[w])
            else:
                work.pop()
                if work:
                    low[work[-1][0]] = min(low[work[-1][0]], low[v])
                if low[v] == index[v]:
                    component = set()
                    while True:
                        w = stack.pop()
                        on_stack.discard(w)
                        component.add(w)
                        if w == v:
                            break
                    if len(component) > 1:
                        found.append(frozenset(component))
    return found


def _within(name: str, package: str) -> bool:
    return name == package or name.startswith(package + ".")


def _targets(source_prefix: str) -> dict[str, set[str]]:
    """For each module in ``source_prefix``, the package modules it uses."""
    out: dict[str, set[str]] = {}
    for u in USES:
        if _within(u.source, source_prefix) and u.target != u.source:
            out.setdefault(u.source, set()).add(u.target)
    return out


def _outside(allowed: tuple[str, ...], targets: set[str]) -> set[str]:
    return {t for t in targets if not any(_within(t, a) for a in allowed)}


# --------------------------------------------------------------------------- the tests


def test_the_walk_sees_the_layout():
    # The rules below are vacuous if the walk finds nothing: the planning modules are there
    # and their imports are seen (exact/tangent.py uses the kernel module and the relaxation).
    assert {f"{PLANNING}.exact.tangent", f"{PLANNING}.exact._tangent_numba",
            f"{PLANNING}.obstacles.base", f"{PLANNING}.sampling.rrt"} <= set(MODULES)
    tangent = _targets(f"{PLANNING}.exact.tangent")[f"{PLANNING}.exact.tangent"]
    assert {f"{PLANNING}.exact._tangent_numba", f"{PLANNING}.exact.disks"} <= tangent


def test_the_walk_finds_every_kind_of_use(tmp_path):
    # A module of the sampling planners that breaks the rules in each way the walk must see:
    # at module level, inside a function, under TYPE_CHECKING, and as an attribute of an
    # imported module; its __main__ block does not count.
    path = tmp_path / "fake.py"
    path.write_text(
        "from __future__ import annotations\n"
        "from typing import TYPE_CHECKING\n"
        "import docopt_cli.planning.plan as plan_module\n"
        "from ..obstacles import disks as d\n"
        "if TYPE_CHECKING:\n"
        "    from ..exact import tangent\n"
        "def f():\n"
        "    from ..obstacles.disks import _DENSE_PAIRS\n"
        "    return d._collide_windowed, plan_module\n"
        "if __name__ == '__main__':\n"
        "    from ..cities import City\n")
    got = {(u.target, u.name) for u in uses(f"{PLANNING}.sampling.fake", path, False)}
    disks = f"{PLANNING}.obstacles.disks"
    assert got == {(f"{PLANNING}.plan", None), (disks, None), (f"{PLANNING}.exact.tangent", None),
                   (disks, "_DENSE_PAIRS"), (disks, "_collide_windowed")}


def test_a_cycle_is_found_where_there_is_one():
    graph = {"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}, "e": set()}
    assert cycles(graph) == [frozenset({"a", "b", "c"})]
    assert cycles({"a": {"b"}, "b": set()}) == []


def test_no_import_cycles():
    found = set(cycles(_graph()))
    new = found - set(KNOWN_CYCLES)
    assert not new, f"import cycles: {[sorted(c) for c in new]}"
    stale = set(KNOWN_CYCLES) - found
    assert not stale, f"no longer cycles, remove from KNOWN_CYCLES: {[sorted(c) for c in stale]}"


def test_kernels_import_only_the_jit_options_and_the_constants():
    kernels = {name: t for name, t in _targets(PLANNING).items()
               if name.rpartition(".")[2].endswith("_numba")}
    assert len(kernels) == 3
    for name, targets in kernels.items():
        assert targets <= {f"{PLANNING}._jit", f"{PLANNING}.constants"}, name


def test_sampling_sees_only_the_interfaces_and_the_result():
    allowed = tuple(f"{PLANNING}.{m}" for m in ("sampling", "obstacles.base", "costs", "result",
                                                "paths", "constants"))
    for name, targets in _targets(f"{PLANNING}.sampling").items():
        assert not _outside(allowed, targets), (name, _outside(allowed, targets))


def test_exact_planners_never_import_the_sampling_ones():
    allowed = tuple(f"{PLANNING}.{m}" for m in ("exact", "obstacles", "costs", "result",
                                                "paths", "constants", "_jit"))
    for name, targets in _targets(f"{PLANNING}.exact").items():
        assert not _outside(allowed, targets), (name, _outside(allowed, targets))


def test_obstacles_import_no_planner():
    allowed = tuple(f"{PLANNING}.{m}" for m in ("obstacles", "constants", "paths", "_jit"))
    for name, targets in _targets(f"{PLANNING}.obstacles").items():
        assert not _outside(allowed, targets), (name, _outside(allowed, targets))


def test_only_plan_imports_both_planner_families():
    both = [name for name, targets in _targets(PACKAGE).items()
            if any(_within(t, f"{PLANNING}.exact") for t in targets)
            and any(_within(t, f"{PLANNING}.sampling") for t in targets)
            and not _within(name, f"{PLANNING}.exact")
            and not _within(name, f"{PLANNING}.sampling")]
    assert both == [f"{PLANNING}.plan"]


def test_the_core_imports_nothing_of_the_edge():
    edge = tuple(f"{PACKAGE}.{m}" for m in ("cli", "config", "sweep", "geo", "runs"))
    for name, targets in _targets(PLANNING).items():
        assert not {t for t in targets if any(_within(t, e) for e in edge)}, name


def _private(name: str | None) -> bool:
    return name is not None and name.startswith("_") and not name.startswith("__")


def _bench_uses() -> list[Use]:
    out = []
    for path in sorted((ROOT / "bench").glob("*.py")):
        out += uses(f"bench.{path.stem}", path, False)
    return out


def test_no_private_name_crosses_into_out_of_or_within_planning():
    crossing = set()
    for u in USES + _bench_uses():
        if u.target == u.source or not _private(u.name):
            continue
        if _within(u.target, PLANNING) or _within(u.source, PLANNING):
            crossing.add((u.source, u.target, u.name))
    unexpected = crossing - set(KNOWN_PRIVATE)
    assert not unexpected, sorted(unexpected)
    stale = set(KNOWN_PRIVATE) - crossing
    assert not stale, f"no longer used, remove from KNOWN_PRIVATE: {sorted(stale)}"


def test_private_modules_are_imported_only_from_their_own_package():
    for u in USES + _bench_uses():
        leaf = u.target.rpartition(".")[2]
        if not _private(leaf) or not _within(u.target, PLANNING):
            continue
        package = u.target.rpartition(".")[0]
        assert _within(u.source, package), (u.source, u.target, u.line)


@pytest.mark.parametrize("old", OLD_MODULES)
def test_the_old_flat_modules_are_gone(old):
    base = ROOT / PACKAGE / "planning"
    assert not (base / f"{old}.py").exists() and not (base / old).is_dir()
    assert f"{PLANNING}.{old}" not in MODULES


def _part(name: str) -> str:
    """The top-level part of the package that a module belongs to: ``cli`` for
    ``docopt_cli.cli.app``, ``runs`` for ``docopt_cli.runs`` (the package itself for its
    ``__init__``)."""
    parts = name.split(".")
    return parts[1] if len(parts) > 1 else parts[0]


def _private_crossings(uses: list[Use]) -> set[tuple[str, str, str]]:
    """``(importer, module, name)`` of each private name read across a module boundary."""
    return {(u.source, u.target, u.name) for u in uses
            if u.target != u.source and _private(u.name) and u.name is not None}


def test_no_private_name_crosses_between_top_level_packages():
    crossing = {c for c in _private_crossings(USES) if _part(c[0]) != _part(c[1])}
    unexpected = crossing - set(KNOWN_PRIVATE)
    assert not unexpected, sorted(unexpected)
    stale = set(KNOWN_PRIVATE) - crossing
    assert not stale, f"no longer used, remove from KNOWN_PRIVATE: {sorted(stale)}"


def test_no_private_name_crosses_a_module_boundary_within_the_edge():
    crossing = {c for c in _private_crossings(USES)
                if _part(c[0]) == _part(c[1]) and _part(c[0]) in EDGE}
    unexpected = crossing - set(KNOWN_PRIVATE_EDGE)
    assert not unexpected, sorted(unexpected)
    stale = set(KNOWN_PRIVATE_EDGE) - crossing
    assert not stale, f"no longer used, remove from KNOWN_PRIVATE_EDGE: {sorted(stale)}"


def test_the_private_name_rules_see_a_planted_crossing(tmp_path):
    # The two rules above are vacuous if a crossing is not seen: a sweep module that reads a
    # private name of cli/ (as sweep/run.py read cli.reports._clean) and one of config/ that
    # reads another config module's private name (as config/plan.py read solve._Model).
    sweep = tmp_path / "sweep_fake.py"
    sweep.write_text("def f():\n    from ..cli.plots import _draw_wind\n    return _draw_wind\n")
    config = tmp_path / "config_fake.py"
    config.write_text("from . import quantities\nX = quantities._parse\n")
    found = _private_crossings(uses(f"{PACKAGE}.sweep.fake", sweep, False)
                               + uses(f"{PACKAGE}.config.fake", config, False))
    assert found == {(f"{PACKAGE}.sweep.fake", f"{PACKAGE}.cli.plots", "_draw_wind"),
                     (f"{PACKAGE}.config.fake", f"{PACKAGE}.config.quantities", "_parse")}
    assert _part(f"{PACKAGE}.sweep.fake") != _part(f"{PACKAGE}.cli.plots")
    assert _part(f"{PACKAGE}.config.fake") == _part(f"{PACKAGE}.config.quantities") == "config"


def test_reports_import_nothing_of_the_cli_or_the_sweep():
    reports = _targets(f"{PACKAGE}.reports")
    assert f"{PACKAGE}.reports.formats" in reports[f"{PACKAGE}.reports.summary"]  # it sees them
    for name, targets in reports.items():
        assert not {t for t in targets if _within(t, f"{PACKAGE}.cli")
                    or _within(t, f"{PACKAGE}.sweep")}, name


def test_the_sweep_imports_nothing_of_the_cli():
    sweep = _targets(f"{PACKAGE}.sweep")
    assert any(f"{PACKAGE}.reports.folder" in t for t in sweep.values())  # it uses reports/
    for name, targets in sweep.items():
        assert not {t for t in targets if _within(t, f"{PACKAGE}.cli")}, name


def test_cli_reports_is_gone():
    # Split into reports/ (issue 27): no shim left at the old path.
    assert not (ROOT / PACKAGE / "cli" / "reports.py").exists()
    assert f"{PACKAGE}.cli.reports" not in MODULES
