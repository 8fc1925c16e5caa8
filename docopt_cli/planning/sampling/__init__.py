"""The sampling planners, for any :class:`~..obstacles.base.Obstacles`: RRT*, informed RRT* and
RRT-Connect (:mod:`.rrt`), the informed batch roadmap (:mod:`.roadmap`), path shortcutting
(:mod:`.shortcut`) and the informed samplers (:mod:`.informed`). They see only the obstacles'
interface, the edge costs' and the result."""
