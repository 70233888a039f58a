# A U-turn: a 2 m wide dead-end corridor; turn left twice at its end and come back out.
name: u_turn
walls:
  - points: [[-3, 0], [5, 0], [5, 2], [-3, 2]]
tasks:
  - {name: u_turn, start: [1.0, 0.75, 0.0], goal: [-1.0, 1.25, 0.5], time_limit: 60}
