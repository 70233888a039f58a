# Routes through the real SLAM map ee346_lab.yaml (/work/shared/maps-real, not copied here), each
# starting 0.75 m from a wall on the right; the goal is where the PD controller was after
# (time_limit - 10) / 2 s of it. scripts/study adds these tasks to a copy of the map's YAML.
tasks:
  - {name: ee346_lab-1, start: [1.69, 3.0, -1.72], goal: [3.50, 3.52, 0.5], time_limit: 40}
  - {name: ee346_lab-2, start: [2.63, 3.72, 2.914], goal: [3.57, 3.45, 0.5], time_limit: 50}
