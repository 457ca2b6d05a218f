# The paper's hardware object (docs/theory.md §7): acrylic rectangle 75 mm x 50 mm
# with 8 holes at the corners and edge midpoints, 6 mm in from the edges
# (positions not published). Uniform plate: CoP at the centroid. Bounds for
# contact fraction f = 0.25 (the hardware runs) plus exact for comparison.
name: acrylic
rho: {count: 201}
classes: ["fraction:0.25", exact]
solver: {method: fast, tolerance: 1.0e-10}
fit: {method: conservative, tolerance: 0.02, max_order: 30, check_factor: 4, dominate: outer}
objects:
  - name: acrylic
    outline: {type: rectangle, width: 0.075, height: 0.050}
    grid_spacing: 0.002
    cop: {rule: centroid}
    contacts:
      rule: points
      # corners, then edge midpoints, counter-clockwise from bottom-left; 6 mm inset
      points: [[-0.0315, -0.019], [0.0315, -0.019], [0.0315, 0.019], [-0.0315, 0.019],
               [0.0, -0.019], [0.0315, 0.0], [0.0, 0.019], [-0.0315, 0.0]]
