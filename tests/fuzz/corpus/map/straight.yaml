# A straight wall: keep 0.75 m from it for 10 m.
name: straight
walls:
  - points: [[-1, 0], [12, 0]]
tasks:
  - {name: straight, start: [0.0, 0.75, 0.0], goal: [10.0, 0.75, 0.5], time_limit: 60}
