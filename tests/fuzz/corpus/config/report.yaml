# wallfollow resolved configuration
train:
  seed: 1  # integer
  rule: q  # q|sarsa|expected_sarsa|double_q
  alpha: 0.2  # learning rate
  gamma: 0.9  # discount
  epsilon0: 0.9  # probability
  beta: 0.985  # decay per episode
  epsilon_min: 0  # probability, floor of the schedule
  q_init: 0  # reward units, initial value of every entry
  return_threshold: 50000  # reward units
  max_steps: 50000  # steps per episode
  truncate_after: 0  # steps without a wall-following reward, 0: off
  max_episodes: 3  # episodes
  max_total_steps: 0  # steps per run, 0: no cap
  convergence_window: 5  # episodes
  suite: ""  # generated training courses gen:N:SEED, or empty
  map_weight: 0.2  # share of episodes on the --map worlds when train.suite is set
  fallback: none  # none|nearest, for states never visited
validate:
  every: 0  # episodes between validation checks, 0: off
  patience: 3  # checks in a row passing every course to stop
  suite: gen:27:200000  # validation courses gen:N:SEED
env:
  spawn: random  # origin|starts|random
  collision_distance: 0.3  # m
  spawn_clearance: 0.6  # m
  start_jitter: 0  # m, uniform +- on x and y of a start pose
  start_jitter_yaw: 0  # rad, uniform +- on the yaw of a start pose
  v_noise: 0  # fraction, Gaussian stddev of the commanded speed
  w_noise: 0  # rad/s, Gaussian stddev added to the commanded turn rate
world:
  robot_radius: 0.1  # m
  robot_density: 20  # kg/m^2
  control_period: 0.1  # s
  substeps: 1  # Box2D steps per control period
  velocity_iterations: 8  # iterations
  position_iterations: 3  # iterations
lidar:
  num_beams: 360  # beams
  angle_min: 0  # rad
  angle_increment: 0.017453292519943295  # rad
  range_min: 0.2  # m
  range_max: 10  # m
  noise_stddev: 0  # m
  dropout: 0  # probability that a beam reports no return
  dropout_value: inf  # inf|zero, what a dropped beam reads
perception:
  front_from: -15  # deg
  front_to: 15  # deg
  front_right_from: -60  # deg
  front_right_to: -30  # deg
  right_from: -105  # deg
  right_to: -75  # deg
  close_below: 0.5  # m
  far_above: 1  # m
  fit_from: -135  # deg
  fit_to: -45  # deg
  fit_max_range: 3  # m
  fit_min_points: 5  # points
  aligned_within: 22.5  # deg
reward:
  good_aligned: 10  # reward units
  close: -5  # reward units
  follow_step: 10  # reward units per step
  collision: -10000  # reward units
actions:
  linear: [0.2, 0.5, 0.8]  # m/s, three values
  angular: [-0.7853981633974483, 0, 0.7853981633974483]  # rad/s, three values
index:
  leaf_size: 4  # surfaces per leaf of the LiDAR's tree
  clearance_margin: 1  # m, exact clearance up to this distance
  visible_sets_from: 65  # surfaces; visible sets for maps this big, 0: off
  visible_set_cell: 0.5  # m, cell side of the visible sets
  visible_set_range: 10  # m, the longest lidar.range_max the sets serve
