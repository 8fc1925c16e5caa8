"""The exact planners: the tangent graph among disks (:mod:`.disks`), and among polygons
Polyanya on a navigation mesh (:mod:`.polyanya`, :mod:`.mesh`) or, in a uniform wind, the
visibility graph over convex vertices (:mod:`.polygons_wind`)."""
