"""``weather.members: all``: one solve per ensemble member, and the spread of their DOC and
flight time. A simple loop over :func:`~docopt_cli.runs.run_solve` (the file is read once,
when the config is validated; each member's solve is independent)."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from ..runs import SolveRun


def run_members(cfg) -> list[tuple[int, SolveRun]]:
    """``(member, SolveRun)`` for every member a validated solve config asks for (all of the
    file's with ``members: all``)."""
    from ..runs import run_solve

    out: list[tuple[int, SolveRun]] = []
    for member in cfg.weather.member_list():
        weather = cfg.weather.model_copy(update={"member": member, "members": None})
        out.append((member, run_solve(cfg.model_copy(update={"weather": weather}))))
    return out


def spread(values) -> dict:
    """Mean, standard deviation (over the members, ddof 0), min, max and the 10th and 90th
    percentiles (linear between order statistics, numpy's default) of finite ``values``;
    None for each when there are none."""
    x = np.asarray([v for v in values if v is not None and np.isfinite(v)], dtype=float)
    if x.size == 0:
        return dict.fromkeys(("mean", "std", "min", "max", "p10", "p90"))
    return {"mean": float(x.mean()), "std": float(x.std()), "min": float(x.min()),
            "max": float(x.max()), "p10": float(np.percentile(x, 10)),
            "p90": float(np.percentile(x, 90))}


def ensemble_block(rows) -> dict:
    """The ``ensemble`` block of ``summary.json``: one row per member and the spread."""
    table = []
    for member, run in rows:
        s = run.solution
        ok = bool(s.success)
        table.append({"member": member, "success": ok,
                      "doc_usd": s.doc_usd if ok else None,
                      "flight_time_s": s.flight_time if ok else None,
                      "air_density_kg_m3": run.problem.mission.air_density,
                      "rounds": None if run.weather is None else run.weather["rounds"],
                      "message": None if ok else s.message})
    return {"members": table,
            "feasible": sum(r["success"] for r in table),
            "doc_usd": spread(r["doc_usd"] for r in table),
            "flight_time_s": spread(r["flight_time_s"] for r in table)}
