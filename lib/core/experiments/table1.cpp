#include "experiments/table1.h"

#include "parallel/parallel_for.h"
#include "pullbounds/linear_bound.h"

#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <sstream>

namespace pullbounds::experiments {

std::string family_of(const std::string& name, const std::string& table_family) {
  const auto u = name.find_last_of('_');
  if (u != std::string::npos && u + 1 < name.size() && name.find_first_not_of("0123456789", u + 1) == std::string::npos)
    return name.substr(0, u);
  return table_family;
}

namespace {

std::string fmt(double v, const char* spec = "%.6g") {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[48];
  std::snprintf(buf, sizeof buf, spec, v);
  return buf;
}

void mean_std(const std::vector<double>& v, double& mean, double& sd) {
  mean = sd = std::numeric_limits<double>::quiet_NaN();
  if (v.empty()) return;
  double s = 0.0;
  for (double x : v) s += x;
  mean = s / static_cast<double>(v.size());
  if (v.size() < 2) return;
  double q = 0.0;
  for (double x : v) q += (x - mean) * (x - mean);
  sd = std::sqrt(q / static_cast<double>(v.size() - 1));  // sample standard deviation
}

std::string class_label(const std::string& key) {
  if (key.rfind("fraction_", 0) == 0) return "fraction " + key.substr(9);
  return key;
}

}  // namespace

Table1 compute_table1(const std::vector<TableSource>& sources, const ConvergenceOptions& options,
                      double flag_threshold) {
  Table1 out;
  out.flag_threshold = flag_threshold;
  if (sources.empty() || !sources.front().table) throw std::invalid_argument("compute_table1: no tables");
  out.classes = sources.front().table->class_keys();
  struct Job {
    const ContactEntry* contact;
    const BoundCurves* curves;
    size_t index;
  };
  std::vector<Job> jobs;
  for (const TableSource& src : sources) {
    for (const std::string& key : out.classes) {
      bool has = false;
      for (const auto& k : src.table->class_keys()) has = has || k == key;
      if (!has) throw std::invalid_argument(src.table->path() + ": has no class '" + key + "' (the report needs the same classes in every table)");
    }
    for (const ObjectEntry& o : src.table->objects()) {
      const std::string family = family_of(o.name, src.family);
      bool seen = false;
      for (const auto& f : out.families) seen = seen || f == family;
      if (!seen) out.families.push_back(family);
      for (size_t k = 0; k < o.contacts.size(); ++k)
        for (const std::string& key : out.classes)
          for (const char* bound : {"upper", "lower"}) {
            ConfigurationDistance c;
            c.family = family;
            c.object = o.name;
            c.contact = static_cast<int>(k);
            c.class_key = key;
            c.bound = bound;
            const BoundCurves& curves = src.table->curves(o.name, k, key);
            c.feasible = curves.feasible;
            jobs.push_back({&o.contacts[k], &curves, out.configurations.size()});
            out.configurations.push_back(std::move(c));
          }
    }
  }
  parallel::for_each_index(static_cast<long>(jobs.size()), 0, [&](long j) {
    const Job& job = jobs[static_cast<size_t>(j)];
    ConfigurationDistance& c = out.configurations[job.index];
    if (!c.feasible) return;
    const bool upper = c.bound == "upper";
    const auto sampled = linear_interpolant(job.contact->rho, upper ? job.curves->omega_hi : job.curves->omega_lo);
    const FourierSeries& fit = upper ? job.curves->upper : job.curves->lower;
    c.samples = distance_to_converge(sampled, options);
    c.fourier = distance_to_converge([&fit](double r) { return fit.value(r); }, options);
    // What the propagation integrates by default (Rates::Certified), by its exact flow.
    const LinearBound certified(*job.curves, upper ? LinearBound::Side::Upper : LinearBound::Side::Lower);
    c.certified = distance_to_converge_flow([&certified](double r, double s) { return certified.advance(r, s); },
                                            options);
    auto relative = [&](const ConvergenceDistance& d) {
      if (c.samples.usable() && d.usable()) return std::abs(d.distance - c.samples.distance) / c.samples.distance;
      if (c.samples.usable() != d.usable()) return std::numeric_limits<double>::infinity();
      return 0.0;
    };
    c.relative_difference = relative(c.fourier);
    c.flagged = c.relative_difference > flag_threshold;
    c.relative_difference_certified = relative(c.certified);
    c.flagged_certified = c.relative_difference_certified > flag_threshold;
  });
  for (const std::string& family : out.families)
    for (const std::string& key : out.classes)
      for (const char* bound : {"upper", "lower"}) {
        Table1Cell cell;
        cell.family = family;
        cell.class_key = key;
        cell.bound = bound;
        std::vector<double> s, f, g;
        for (const auto& c : out.configurations) {
          if (c.family != family || c.class_key != key || c.bound != bound) continue;
          if (!c.feasible) {
            ++cell.excluded;
            continue;
          }
          if (c.flagged) ++cell.flagged;
          if (c.flagged_certified) ++cell.flagged_certified;
          if (!c.samples.usable()) {
            ++cell.not_converged;
            continue;
          }
          s.push_back(c.samples.distance);
          if (c.fourier.usable()) f.push_back(c.fourier.distance);
          if (c.certified.usable()) g.push_back(c.certified.distance);
        }
        cell.n = static_cast<int>(s.size());
        mean_std(s, cell.mean, cell.std);
        mean_std(f, cell.mean_fourier, cell.std_fourier);
        mean_std(g, cell.mean_certified, cell.std_certified);
        out.cells.push_back(cell);
      }
  return out;
}

std::string table1_markdown(const Table1& t) {
  std::ostringstream md;
  auto cell = [&](const std::string& family, const std::string& key, const std::string& bound) -> const Table1Cell& {
    for (const auto& c : t.cells)
      if (c.family == family && c.class_key == key && c.bound == bound) return c;
    throw std::logic_error("missing cell");
  };
  auto header = [&] {
    md << "| family | bound |";
    for (const auto& k : t.classes) md << " " << class_label(k) << " |";
    md << "\n|---|---|";
    for (size_t i = 0; i < t.classes.size(); ++i) md << "---|";
    md << "\n";
  };
  md << "# Table I: distance to convergence\n\n"
     << "Distance pulled (metres) in a straight line for the deviation rho to fall from 90 degrees to 1 degree,\n"
     << "integrating rho' = gamma(rho) with gamma the upper (alpha) or lower (beta) bound of each class\n"
     << "(docs/theory.md §5). Mean +- sample standard deviation over the configurations (object, contact) of a family;\n"
     << "(n) configurations in the cell, with se = std / sqrt(n), the standard error of the mean (a family\n"
     << "of n random objects is one draw: two draws differ by about sqrt(2) se); configurations whose class\n"
     << "is empty (docs/theory.md §3) are left out and counted.\n\n"
     << "## From the sampled bound curves (linear interpolation)\n\n";
  header();
  for (const auto& family : t.families)
    for (const char* bound : {"upper", "lower"}) {
      md << "| " << family << " | " << bound << " |";
      for (const auto& k : t.classes) {
        const auto& c = cell(family, k, bound);
        md << " " << fmt(c.mean, "%.4f") << " +- " << fmt(c.std, "%.4f") << " (" << c.n << "; se "
           << fmt(c.n > 0 ? c.std / std::sqrt(static_cast<double>(c.n)) : NAN, "%.4f") << ")";
        if (c.excluded) md << ", " << c.excluded << " empty";
        if (c.not_converged) md << ", " << c.not_converged << " not converged";
        md << " |";
      }
      md << "\n";
    }
  // A section of distances from a bound curve derived from the samples,
  // with the count of configurations that differ from the samples' distance.
  auto derived = [&](const char* title, auto mean_of, auto std_of, auto flagged_of) {
    md << "\n## " << title << "\n\n";
    header();
    int flagged = 0;
    for (const auto& family : t.families)
      for (const char* bound : {"upper", "lower"}) {
        md << "| " << family << " | " << bound << " |";
        for (const auto& k : t.classes) {
          const auto& c = cell(family, k, bound);
          md << " " << fmt(mean_of(c), "%.4f") << " +- " << fmt(std_of(c), "%.4f");
          if (flagged_of(c)) md << " (" << flagged_of(c) << " differ > " << fmt(100 * t.flag_threshold, "%.0f") << "%)";
          flagged += flagged_of(c);
          md << " |";
        }
        md << "\n";
      }
    return flagged;
  };
  const int flagged = derived(
      "From the Fourier fits (conservative)", [](const Table1Cell& c) { return c.mean_fourier; },
      [](const Table1Cell& c) { return c.std_fourier; }, [](const Table1Cell& c) { return c.flagged; });
  const int flagged_certified = derived(
      "From the certified curves (min of fit and cell envelope, proven at every rho)",
      [](const Table1Cell& c) { return c.mean_certified; }, [](const Table1Cell& c) { return c.std_certified; },
      [](const Table1Cell& c) { return c.flagged_certified; });
  const size_t n = t.configurations.size();
  md << "\n" << flagged << " of " << n << " (configuration, class, bound) distances differ by more than "
     << fmt(100 * t.flag_threshold, "%.0f") << "% between the fits and the samples (flag = 1 in convergence.csv); "
     << flagged_certified << " of " << n << " between the certified curves and the samples (flag_certified = 1).\n";
  return md.str();
}

std::string table1_csv(const Table1& t) {
  std::ostringstream csv;
  csv << "family,class,bound,mean,std,n,excluded,not_converged,mean_fourier,std_fourier,flagged,std_error,"
         "mean_certified,std_certified,flagged_certified\n";
  for (const auto& family : t.families)
    for (const auto& c : t.cells) {
      if (c.family != family) continue;
      csv << c.family << "," << c.class_key << "," << c.bound << "," << fmt(c.mean, "%.9g") << "," << fmt(c.std, "%.9g")
        << "," << c.n << "," << c.excluded << "," << c.not_converged << "," << fmt(c.mean_fourier, "%.9g") << ","
        << fmt(c.std_fourier, "%.9g") << "," << c.flagged << ","
        << fmt(c.n > 0 ? c.std / std::sqrt(static_cast<double>(c.n)) : NAN, "%.9g") << ","
        << fmt(c.mean_certified, "%.9g") << "," << fmt(c.std_certified, "%.9g") << "," << c.flagged_certified << "\n";
    }
  return csv.str();
}

std::string configurations_csv(const Table1& t) {
  std::ostringstream csv;
  csv << "family,object,contact,class,bound,feasible,distance_samples_m,distance_fourier_m,relative_difference,flag,"
         "distance_certified_m,relative_difference_certified,flag_certified\n";
  for (const auto& c : t.configurations) {
    csv << c.family << "," << c.object << "," << c.contact << "," << c.class_key << "," << c.bound << ","
        << (c.feasible ? 1 : 0) << ",";
    if (c.feasible) {
      csv << (c.samples.usable() ? fmt(c.samples.distance, "%.9g") : std::string("inf")) << ","
          << (c.fourier.usable() ? fmt(c.fourier.distance, "%.9g") : std::string("inf")) << ","
          << fmt(c.relative_difference, "%.6g") << "," << (c.flagged ? 1 : 0) << ","
          << (c.certified.usable() ? fmt(c.certified.distance, "%.9g") : std::string("inf")) << ","
          << fmt(c.relative_difference_certified, "%.6g") << "," << (c.flagged_certified ? 1 : 0) << "\n";
    } else {
      csv << ",,,0,,,0\n";
    }
  }
  return csv.str();
}

}  // namespace pullbounds::experiments
