"""Restricted airspace at the flight altitude as the planners see it: the
:class:`~.base.Obstacles` interface (:mod:`.base`), disks (:mod:`.disks`) and polygons
(:mod:`.polygons`)."""
