"""Minimum-DOC path planning through restricted airspace: cylinders (disks at the flight
altitude), building footprints and no-fly zones (polygons).

``cities`` holds the cities and gives the obstacles at an altitude; ``obstacles`` defines the
``Obstacles`` interface the sampling planners use (``obstacles.base``) and its
implementations, disks and polygons, with their exact segment tests; ``exact`` holds the exact
planners (the tangent graph among disks, Polyanya and the visibility graph among polygons) and
the table that picks one; ``sampling`` the sampling planners (RRT*, informed RRT*,
RRT-Connect, the informed batch roadmap, shortcutting), for any obstacles; ``costs`` and
``wind`` the edge costs; ``result`` what a planner returns; ``plan`` ties a planner to the
cruise solver. The import rules among them are a test (tests/test_import_rules.py).
"""
