"""The sampling planners, for any :class:`~..obstacles.base.Obstacles`: RRT*, informed RRT* and
RRT-Connect (:mod:`.rrt`), the informed batch roadmap (:mod:`.roadmap`), and path shortcutting
(:mod:`.shortcut`)."""
