// Loads a shipped table and prints one bound pair (README, "Quick start").
// Run from the repository root: load_table [TABLE]
#include <pullbounds/table.h>

#include <cstdio>
#include <exception>

int main(int argc, char** argv) {
  try {
    const pullbounds::Table t = pullbounds::Table::open(argc > 1 ? argv[1] : "tables/acrylic.h5");
    const pullbounds::BoundCurves& c = t.curves("acrylic", 0, "fraction_0.25");
    const double rho = 0.5;  // rad: pull direction relative to contact -> CoP
    // upper >= the class's true upper bound at every rho, lower <= the true lower bound (rad/m)
    std::printf("omega in [%.4f, %.4f] rad/m\n", c.lower.value(rho), c.upper.value(rho));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "load_table: %s\n", e.what());
    return 1;
  }
}
