# An outside 90-degree corner: the wall turns away to the right; turn right around it.
name: outside_corner
walls:
  - points: [[-1, 0], [4, 0], [4, -6]]
tasks:
  - {name: outside_corner, start: [0.0, 0.75, 0.0], goal: [4.75, -4.0, 0.5], time_limit: 60}
