"""Geographic input: longitude/latitude projected to a local metric frame (pyproj), building
footprints and no-fly zones from GeoJSON or OpenStreetMap extracts (pyosmium), and heights.

This is the edge between files and the planner: it reads and checks the files and hands the
core plain polygons in metres (see :mod:`docopt_cli.planning.cities`). It needs the
``geo`` extra (shapely, pyproj); OpenStreetMap extracts also the ``osm`` extra (osmium).
"""
