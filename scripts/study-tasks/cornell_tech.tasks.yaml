# Routes through the real SLAM map cornell_tech.yaml (/work/shared/maps-real, not copied here), each
# starting 0.75 m from a wall on the right; the goal is where the PD controller was after
# (time_limit - 10) / 2 s of it. scripts/study adds these tasks to a copy of the map's YAML.
tasks:
  - {name: cornell_tech-1, start: [-4.0, 0.75, 0], goal: [-3.51, 4.34, 0.5], time_limit: 60}
  - {name: cornell_tech-2, start: [5.55, -1.5, -1.5708], goal: [6.36, -2.93, 0.5], time_limit: 40}
  - {name: cornell_tech-3, start: [6.55, -3.5, 1.5708], goal: [5.64, -4.32, 0.5], time_limit: 50}
  - {name: cornell_tech-4, start: [-1.0, 4.25, 3.1416], goal: [-4.51, 3.13, 0.5], time_limit: 70}
  - {name: cornell_tech-5, start: [-6.75, 2.5, -1.5708], goal: [-1.83, 0.79, 0.5], time_limit: 60}
  - {name: cornell_tech-6, start: [2.95, 3.5, -1.5708], goal: [6.43, 2.81, 0.5], time_limit: 60}
  - {name: cornell_tech-7, start: [-6.05, -2.0, 1.5708], goal: [-6.46, -3.13, 0.5], time_limit: 50}
