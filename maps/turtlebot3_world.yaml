# A TurtleBot3-world-like course for the turtlebot3_burger profile: a regular hexagon of 0.1 m
# walls, 5 m between opposite sides (5.77 m from corner to corner), and nine round pillars
# (radius 0.15 m) on a 1.1 m grid, as in ROBOTIS' turtlebot3_world. The narrowest gap between a
# pillar and a wall is 0.85 m: the Triton's 0.75 m wall distance does not fit beside a pillar.
# Starts and the task are 0.3 m (the middle of the profile's Good band) from a wall on the
# robot's right, heading along it.
name: turtlebot3_world
wall_thickness: 0.1
walls:
  - points: [[2.8868, 0], [1.4434, 2.5], [-1.4434, 2.5], [-2.8868, 0], [-1.4434, -2.5], [1.4434, -2.5], [2.8868, 0]]
obstacles:
  - [-1.1, -1.1, 0.15]
  - [-1.1, 0, 0.15]
  - [-1.1, 1.1, 0.15]
  - [0, -1.1, 0.15]
  - [0, 0, 0.15]
  - [0, 1.1, 0.15]
  - [1.1, -1.1, 0.15]
  - [1.1, 0, 0.15]
  - [1.1, 1.1, 0.15]
starts:
  - [0, -2.2, 0]  # along the side facing 270 degrees
  - [1.9053, -1.1, 1.0472]  # along the side facing 330 degrees
  - [1.9053, 1.1, 2.0944]  # along the side facing 30 degrees
  - [0, 2.2, 3.1416]  # along the side facing 90 degrees
  - [-1.9053, 1.1, -2.0944]  # along the side facing 150 degrees
  - [-1.9053, -1.1, -1.0472]  # along the side facing 210 degrees
  - [0, 0.45, 0]  # round the middle pillar, clockwise
  - [1.1, -0.65, 0]  # round a pillar of the bottom row, clockwise
tasks:
  # Five sides of the hexagon counter-clockwise, from the middle of the bottom side to the middle
  # of the lower left one (12.7 m along the sides 0.3 m in).
  - {name: hexagon_loop, start: [0, -2.2, 0], goal: [-1.9053, -1.1, 0.25], time_limit: 240}
