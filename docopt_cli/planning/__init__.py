"""Minimum-DOC path planning through restricted airspace modelled as vertical cylinders.

At constant altitude a cylinder is a disk; a path is a polyline in the horizontal plane.
``city`` builds the disks, ``geometry`` defines the ``Obstacles`` interface the planners use
(``Disks`` is its implementation) and tests segments against disks, ``visibility`` is the exact
shortest-path planner (tangent visibility graph), ``rrt`` the sampling planners (RRT* and
informed RRT*), ``plan`` ties a planner to the cruise solver.
"""
