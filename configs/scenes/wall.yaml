# A wall across the acrylic experiment's table, open at the top: pulls from
# the left half to the right half must go around it.
# Keys (pullbounds-plan --obstacles): obstacles (solid polygons, world frame,
# m, either orientation), finger_radius (m), workspace [W, H] (m).
obstacles:
  - [[0.44, 0.00], [0.47, 0.00], [0.47, 0.42], [0.44, 0.42]]
finger_radius: 0.005
workspace: [0.91, 0.61]
