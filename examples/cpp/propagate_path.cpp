// Guaranteed orientation bounds along a pull (docs/runtime.md).
// Run from the repository root: propagate_path [TABLE [PATH.csv]]
#include <pullbounds/propagation.h>

#include <cstdio>
#include <exception>

int main(int argc, char** argv) {
  try {
    const pullbounds::Table t = pullbounds::Table::open(argc > 1 ? argv[1] : "tables/acrylic.h5");
    const pullbounds::BoundPropagator prop(t.curves("acrylic", 2, "fraction_0.25"));  // build once
    const std::vector<pullbounds::Segment> path =
        pullbounds::read_path_csv(argc > 2 ? argv[2] : "configs/paths/s_curve.csv");
    // The contact starts at the origin (m) with theta known exactly, 2.5 rad.
    const pullbounds::BoundsAlongPath b = prop.propagate({0.0, 0.0}, {2.5, 2.5}, path);
    const pullbounds::OrientationInterval end = b.final_bounds();  // rad
    std::printf("theta in [%.6f, %.6f] rad after %.4f m\n", end.lower, end.upper, b.nodes.back().s);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "propagate_path: %s\n", e.what());
    return 1;
  }
}
