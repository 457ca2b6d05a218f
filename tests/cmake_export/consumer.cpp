// Loads a table through the installed runtime and prints alpha_hat, beta_hat at rho = 0.5.
#include <pullbounds/build_info.h>
#include <pullbounds/table.h>

#include <cstdio>

int main(int argc, char** argv) {
  if (argc != 2) return 2;
  try {
    const pullbounds::Table t = pullbounds::Table::open(argv[1]);
    const auto& o = t.objects().front();
    const auto& c = o.contacts.front().classes.front();
    std::printf("pullbounds %s: %s contact 0 %s alpha(0.5) = %.6f beta(0.5) = %.6f rad/m\n",
                pullbounds::version_string(), o.name.c_str(), c.class_key.c_str(), c.upper.value(0.5),
                c.lower.value(0.5));
    return 0;
  } catch (const pullbounds::TableError& e) {
    std::fprintf(stderr, "consumer: %s\n", e.what());
    return 1;
  }
}
