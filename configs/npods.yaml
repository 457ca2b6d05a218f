# Random n-pods (docs/theory.md §8): 30 bipods, 30 tripods, 30 quadrapods, seeded.
# Foot i is a random ellipse inside sector i of a disc of radius 0.125 m; every
# foot's area is (0.01 +- 0.0025) of the disc's whatever n is (the authors'
# Table I generator, docs/theory.md §8): area_fraction and area_jitter are totals over the
# n feet, so 0.01 n and 0.0025 n. CoP: area centroid of the feet
# (uniform pressure). Contact: the centre of one randomly chosen foot.
name: npods
rho: {count: 201}
classes: [exact, "fraction:0.5", peshkin]
solver: {method: fast, tolerance: 1.0e-10}
fit: {method: conservative, tolerance: 0.02, max_order: 30, check_factor: 4}
defaults:
  grid_spacing: 0.004
  cop: {rule: centroid}
  contacts: {rule: foot, foot: random}
  peshkin: {disc_vertices: 100, grid_spacing: 0.005}
objects:
  - {name: bipod, count: 30, outline: {type: npod, feet: 2, radius: 0.125, area_fraction: 0.02, area_jitter: 0.005, seed: 2017}}
  - {name: tripod, count: 30, outline: {type: npod, feet: 3, radius: 0.125, area_fraction: 0.03, area_jitter: 0.0075, seed: 2018}}
  - {name: quadrapod, count: 30, outline: {type: npod, feet: 4, radius: 0.125, area_fraction: 0.04, area_jitter: 0.01, seed: 2019}}
