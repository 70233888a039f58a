# The course world of the report's class: an 8 m x 8 m square of 0.077 m walls centred at the
# origin, with four interior walls. Coordinates in meters, yaw in radians (CCW from +x).
name: largemaze
wall_thickness: 0.077
walls:
  - points: [[-4, -4], [4, -4], [4, 4], [-4, 4], [-4, -4]]   # outer square
  - {center: [0, -2], length: 4, angle: 0}                    # horizontal 4 m
  - {center: [-2.5, 0], length: 3, angle: 0}                  # horizontal 3 m
  - {center: [-1, 2], length: 6, angle: 0}                    # horizontal 6 m
  - {center: [2, 1], length: 2, angle: 1.5707963267948966}    # vertical 2 m
# Training spawns, each 0.75 m from a wall on the robot's right, heading along it.
starts:
  - [0.0, -3.25, 0.0]                    # along the bottom wall, heading +x
  - [3.25, -1.0, 1.5707963267948966]     # along the right wall, heading +y
  - [1.0, 3.25, 3.141592653589793]       # along the top wall, heading -x
  - [-3.25, -1.0, -1.5707963267948966]   # along the left wall, heading -y
  - [0.0, -1.25, 3.141592653589793]      # above the 4 m wall, heading -x
  - [-1.0, 2.75, 0.0]                    # above the 6 m wall, heading +x
  - [2.75, 1.0, -1.5707963267948966]     # right of the vertical wall, heading -y
  - [-2.5, 0.75, 3.141592653589793]      # above the 3 m wall, heading -x
tasks:
  - {name: maze_loop, start: [0.0, -3.25, 0.0], goal: [3.25, 2.0, 0.4], time_limit: 120}
