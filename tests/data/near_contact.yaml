# The public example of docs/theory.md §4.3 as a table: MIT rect1 (90 mm
# square), 4 mm grid, press-pull CoP at weight 0.99 toward the contact
# (-0.009, -0.045), i.e. 0.46 mm from it. The monotone searches missed
# omega_lo ~ -429.8 rad/m at rho = 0.14 (they gave -291.9); a table built by
# sweep + fit verified and was unsafe by up to 136 rad/m for rho in
# [0.137, 0.144]. omega_cover_test builds this table and checks it there.
name: near_contact
rho: {count: 201}
classes: [exact]
solver: {method: fast, tolerance: 1.0e-10}
fit: {method: conservative, tolerance: 5.0, max_order: 40, check_factor: 4}
objects:
  - name: rect1
    outline: {type: rectangle, width: 0.090, height: 0.090}
    grid_spacing: 0.004
    cop: {rule: press_pull, weight: 0.99}
    contacts: {rule: points, points: [[-0.009, -0.045]]}
