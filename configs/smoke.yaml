# Tiny config for tests: coarse grids, few rho samples, one plate, one
# triangle and one tripod, all three kinds of class.
name: smoke
rho: {count: 17}
classes: [exact, "fraction:0.5", peshkin]
solver: {method: fast, tolerance: 1.0e-10}
fit: {method: conservative, tolerance: 0.05, max_order: 12, check_factor: 4}
defaults:
  grid_spacing: 0.012
  cop: {rule: press_pull, weight: 0.3333333333333333}
  contacts: {rule: arc_length, count: 3}
  peshkin: {disc_vertices: 24, grid_spacing: 0.02}
objects:
  - {name: square, outline: {type: rectangle, width: 0.09, height: 0.09}}
  - {name: tri1, outline: {type: polygon, vertices: [[0.045, 0.045], [-0.0809, 0.045], [0.045, -0.08087]]}}
  - name: tripod
    outline: {type: npod, feet: 3, radius: 0.125, seed: 11}
    grid_spacing: 0.008
    cop: {rule: centroid}
    contacts: {rule: foot, foot: random}
