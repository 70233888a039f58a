# An inside 90-degree corner: the wall ahead forces a left turn, then follow it up.
name: inside_corner
walls:
  - points: [[-1, 0], [5, 0], [5, 8]]
tasks:
  - {name: inside_corner, start: [0.0, 0.75, 0.0], goal: [4.25, 5.0, 0.5], time_limit: 60}
