"""``map.html``: the route, the footprints, the zones and the cylinders on a Leaflet map that
opens offline.

Leaflet (BSD-2-Clause, ``static/``) is inlined into the page with its licence notice, so the
file needs no network; there are no tiles unless a tile URL is given. With geographic input the
map is in longitude/latitude; a city of cylinders in metres is drawn in Leaflet's flat
``CRS.Simple`` (x east, y north).
"""

from __future__ import annotations

import html
import json
from importlib import resources

import numpy as np

from .plots import planner_name


def _static(name: str) -> str:
    return resources.files("docopt_cli.cli").joinpath("static").joinpath(name).read_text("utf-8")


def _script_safe(text: str) -> str:
    """Text that cannot close the ``<script>`` element it is put in."""
    return text.replace("</", "<\\/")


def map_data(route, summary: dict) -> dict:
    """The map's layers as plain data: ``[lat, lon]`` (or ``[y, x]``) rings and lines."""
    city = route.city
    frame = getattr(city, "frame", None)
    digits = 7 if frame is not None else 2

    def ll(xy):
        xy = np.asarray(xy, dtype=float).reshape(-1, 2)
        if frame is not None:
            lon, lat = frame.to_lonlat(xy[:, 0], xy[:, 1])
            pts = np.column_stack([lat, lon])
        else:
            pts = xy[:, ::-1]
        return np.round(pts, digits).tolist()

    altitude = route.problem.mission.altitude or 0.0
    data: dict = {"geographic": frame is not None, "shapes": [], "outline": [], "disks": []}
    if hasattr(city, "shapes"):
        blocks = city.blocks(altitude)
        for g, name, kind, b in zip(city.shapes, city.names, city.kinds, blocks):
            data["shapes"].append({"ring": ll(np.asarray(g.exterior.coords)), "name": name,
                                   "kind": kind, "blocking": bool(b)})
        outline = city.blocking(altitude, route.clearance)
        data["outline"] = [ll(r) for r in outline.rings()]
        cyl = city.cylinders
    else:
        cyl = city
    if cyl is not None and len(cyl):
        for i in range(len(cyl)):
            data["disks"].append({"center": ll([cyl.x[i], cyl.y[i]])[0],
                                  "radius": float(cyl.radius[i]),
                                  "blocking": bool(cyl.height[i] >= altitude),
                                  "name": f"obstacle {i} ({cyl.height[i]:.0f} m)"})
    wp = route.path.waypoints
    data["route"] = ll(wp)
    data["start"], data["goal"] = ll(wp[0])[0], ll(wp[-1])[0]
    data["label"] = (f"{planner_name(route.path.planner)}: "
                     f"{route.path.length / 1000:.3f} km, DOC "
                     f"{summary.get('doc_usd', float('nan')):.4f} USD at {altitude:g} m")
    data["attribution"] = getattr(city, "attribution", None) or ""
    data["legend"] = _legend(data, route.clearance)
    return data


def _legend(data: dict, clearance: float) -> list[list[str]]:
    """``[css of the swatch, label]`` of each layer the map has, and only those."""
    items = []
    kinds = {(s["kind"], s["blocking"]) for s in data["shapes"]}
    disks = {d["blocking"] for d in data["disks"]}
    if ("building", True) in kinds:
        items.append(["background:#4a4a4a", "blocking building"])
    if ("building", False) in kinds:
        items.append(["background:#dcdcdc", "lower building"])
    if True in disks:
        items.append(["background:#4a4a4a;border-radius:50%", "blocking obstacle"])
    if False in disks:
        items.append(["background:#dcdcdc;border-radius:50%", "lower obstacle"])
    if ("zone", True) in kinds:
        items.append(["background:rgba(214,39,40,0.4)", "no-fly zone"])
    if ("zone", False) in kinds:
        items.append(["border-top:2px dotted #d62728;height:0", "no-fly zone above or below"])
    if data["outline"] and clearance > 0:
        items.append(["border-top:2px dashed #111;height:0",
                      f"blocking outline with {clearance:g} m clearance"])
    items += [["background:#1f77b4", "route"],
              ["background:#1f77b4;border-radius:50%", "start"],
              ["background:#000;border-radius:50%", "goal"]]
    return items


_PAGE = """<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<title>{title}</title>
<meta name="viewport" content="width=device-width, initial-scale=1">
<style>
{css}
html, body {{ height: 100%; margin: 0; }}
#map {{ height: 100%; background: #f4f4f0; }}
.doc-aero-legend {{ background: white; padding: 6px 8px; font: 12px sans-serif;
  border-radius: 4px; box-shadow: 0 0 4px rgba(0,0,0,0.3); }}
.doc-aero-legend i {{ display: inline-block; width: 14px; height: 10px; margin-right: 4px; }}
</style>
</head>
<body>
<div id="map"></div>
<!--
{license}
-->
<script>
{leaflet}
</script>
<script>
var DATA = {data};
var TILES = {tiles};
(function () {{
  var opts = DATA.geographic ? {{}} : {{crs: L.CRS.Simple, minZoom: -5}};
  var map = L.map("map", opts);
  map.attributionControl.setPrefix(
    '<a href="https://leafletjs.com">Leaflet</a> (BSD-2-Clause)');
  if (DATA.attribution) map.attributionControl.addAttribution(DATA.attribution);
  if (TILES) L.tileLayer(TILES, {{maxZoom: 19}}).addTo(map);
  var styles = {{
    building: [{{color: "#b5b5b5", weight: 0.5, fillColor: "#dcdcdc", fillOpacity: 0.8}},
               {{color: "#333", weight: 0.5, fillColor: "#4a4a4a", fillOpacity: 0.9}}],
    zone: [{{color: "#d62728", weight: 1, dashArray: "2 4", fill: false}},
           {{color: "#d62728", weight: 1.2, fillColor: "#d62728", fillOpacity: 0.25}}]
  }};
  DATA.shapes.forEach(function (s) {{
    L.polygon(s.ring, styles[s.kind][s.blocking ? 1 : 0]).bindTooltip(s.name).addTo(map);
  }});
  DATA.disks.forEach(function (d) {{
    L.circle(d.center, {{radius: d.radius, color: "#333", weight: 0.5,
      fillColor: d.blocking ? "#4a4a4a" : "#dcdcdc", fillOpacity: 0.8}})
      .bindTooltip(d.name).addTo(map);
  }});
  DATA.outline.forEach(function (r) {{
    L.polygon(r, {{color: "#111", weight: 1, dashArray: "4 3", fill: false,
      interactive: false}}).addTo(map);
  }});
  var route = L.polyline(DATA.route, {{color: "#1f77b4", weight: 4,
    className: "doc-aero-route"}}).bindTooltip(DATA.label).addTo(map);
  L.circleMarker(DATA.start, {{radius: 7, color: "#1f77b4", fillOpacity: 1,
    className: "doc-aero-start"}}).bindTooltip("start").addTo(map);
  L.circleMarker(DATA.goal, {{radius: 7, color: "#000", fillOpacity: 1,
    className: "doc-aero-goal"}}).bindTooltip("goal").addTo(map);
  map.fitBounds(route.getBounds().pad(0.15));
  var legend = L.control({{position: "topright"}});
  legend.onAdd = function () {{
    var div = L.DomUtil.create("div", "doc-aero-legend");
    var esc = function (t) {{ return t.replace(/&/g, "&amp;").replace(/</g, "&lt;"); }};
    div.innerHTML = "<b>" + esc(DATA.label) + "</b>" + DATA.legend.map(function (it) {{
      return "<br><i style='" + it[0] + "'></i>" + esc(it[1]);
    }}).join("");
    return div;
  }};
  legend.addTo(map);
  L.control.scale({{imperial: false, position: "bottomleft"}}).addTo(map);
  document.body.setAttribute("data-route-points", String(DATA.route.length));
}})();
</script>
</body>
</html>
"""


def map_html(route, summary: dict, *, tiles: str | None = None) -> str:
    """The self-contained HTML page of a planned route (see the module's docstring).

    Parameters
    ----------
    route : RoutePlan
        The planned route.
    summary : dict
        Its ``summary.json`` (for the DOC shown).
    tiles : str, optional
        A tile URL template (``.../{z}/{x}/{y}.png``); none by default, so that the page
        makes no request.
    """
    data = map_data(route, summary)
    return _PAGE.format(
        title=html.escape(f"doc-aero: {data['label']}"),
        css=_static("leaflet.css"),
        license=_static("LICENSE-leaflet.txt").replace("--", "- -"),
        leaflet=_script_safe(_static("leaflet.js")),
        data=_script_safe(json.dumps(data, allow_nan=False)),
        tiles=_script_safe(json.dumps(tiles)))
