# Starts in the real SLAM map olin_ac109.yaml (/work/shared/maps-real, not copied here) for
# training on it (a screening row of scripts/study; it is not in the held-out set), each 0.5-0.6 m
# from a wall on the right, heading along it (the first from wallfollow-map --suggest; the rooms
# have no 0.75 m of free space beside a straight wall). scripts/study adds them to a copy of the
# map's YAML.
starts:
  - [3.016, -0.143, 0]
  - [2.1, 1.5, -1.865]
  - [2.35, 1.5, 1.5708]
  - [4.0, -0.1, 3.1416]
