# An I-turn: a 180-degree turn around the free end of a thin wall, back along its other side.
name: i_turn
walls:
  - points: [[-3, 0], [4, 0]]
tasks:
  - {name: i_turn, start: [0.0, 0.75, 0.0], goal: [0.0, -0.75, 0.5], time_limit: 60}
