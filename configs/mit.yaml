# The objects of the MIT pushing dataset (Yu et al., IROS 2016; shapes and masses
# as that dataset gives them) under the paper's protocol (docs/theory.md §8):
# 4 mm grid plus outline, 10 contacts evenly
# spaced by arc length, press-pull CoP with w = 1/3, 201 rho samples on
# [-pi, pi], classes exact, fraction 0.5 and Peshkin (100-gon disc, 5 mm grid).
# Ellipses are 100-gons: area error 0.066% (< 0.1%).
name: mit
rho: {count: 201}
classes: [exact, "fraction:0.5", peshkin]
solver: {method: fast, tolerance: 1.0e-10}
fit: {method: conservative, tolerance: 0.02, max_order: 30, check_factor: 4}
defaults:
  grid_spacing: 0.004
  cop: {rule: press_pull, weight: 0.3333333333333333}
  contacts: {rule: arc_length, count: 10}
  peshkin: {disc_vertices: 100, grid_spacing: 0.005}
objects:
  - {name: rect1, mass: 0.8374, outline: {type: rectangle, width: 0.090, height: 0.090}}
  - {name: rect2, mass: 1.045, outline: {type: rectangle, width: 0.08991, height: 0.11258}}
  - {name: rect3, mass: 1.2508, outline: {type: rectangle, width: 0.13501, height: 0.08994}}
  - {name: tri1, mass: 0.8028, outline: {type: polygon, vertices: [[0.045, 0.045], [-0.0809, 0.045], [0.045, -0.08087]]}}
  - {name: tri2, mass: 0.9826, outline: {type: polygon, vertices: [[0.045, 0.045], [-0.106, 0.045], [0.045, -0.08087]]}}
  - {name: tri3, mass: 1.1326, outline: {type: polygon, vertices: [[0.045, 0.045], [-0.1315, 0.045], [0.045, -0.08061]]}}
  - {name: ellip1, mass: 0.8937, outline: {type: ellipse, a: 0.0525, b: 0.0525, vertices: 100}}
  - {name: ellip2, mass: 1.1104, outline: {type: ellipse, a: 0.0525, b: 0.065445, vertices: 100}}
  - {name: ellip3, mass: 1.3338, outline: {type: ellipse, a: 0.0525, b: 0.0785, vertices: 100}}
  - {name: hex, mass: 0.9827, outline: {type: regular_polygon, sides: 6, circumradius: 0.0605}}
  - {name: butter, mass: 1.1974, outline: {type: csv, file: data/butter_outline.csv}}
