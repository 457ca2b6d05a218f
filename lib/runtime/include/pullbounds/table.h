#pragma once
/// \file
/// Reading a pullbounds bound table (tables/SCHEMA.md). Units: metres,
/// radians, omega in radians per metre of contact travel (CCW positive).
///
///   pullbounds::Table t = pullbounds::Table::open("tables/acrylic.h5");
///   const pullbounds::BoundCurves& c = t.curves("acrylic", 0, "fraction_0.25");
///   double alpha = c.upper.value(rho), beta = c.lower.value(rho);
///
/// open() validates everything it loads and throws TableError naming the file
/// and dataset: unknown schema major, missing datasets or attributes (no
/// defaults), wrong shapes, NaN/inf, and the semantics: every fit must be
/// proven on the safe side of every certified cell (check_domination), and the
/// upper fit must not fall below the lower one at the samples.
/// A loaded Table is immutable and thread-safe to read.

#include "pullbounds/cell_set.h"
#include "pullbounds/fit_method.h"
#include "pullbounds/fourier.h"

#include <stdexcept>
#include <string>
#include <vector>
#include "pullbounds/point.h"
#include "pullbounds/visibility.h"

PULLBOUNDS_PUBLIC_BEGIN
namespace pullbounds {

class TableError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The one exception for "the bound class is empty here" (docs/theory.md §3: no
/// distribution of the class has this CoP, BoundCurves::feasible == false),
/// thrown wherever bounds, a propagation, a plan or a pressure distribution of
/// such a class is asked for. An invalid_argument: that (contact, class)
/// cannot be served, whatever else is tried.
class EmptyClassError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// One class at one contact: samples and fits of alpha (upper) and beta (lower).
struct BoundCurves {
  std::string class_key;             ///< "exact", "fraction_0.5", "peshkin"
  bool feasible = false;             ///< false: the class is empty here (no fits)
  std::vector<double> omega_lo;      ///< beta samples at ContactEntry::rho, rad/m
  std::vector<double> omega_hi;      ///< alpha samples
  std::vector<BoundStatus> status;   ///< per sample: Ok, or InfeasibleClass at every sample of an empty class
  FourierSeries upper;               ///< alpha_hat
  FourierSeries lower;               ///< beta_hat
  FitMethod fit_method = FitMethod::Conservative;
  double max_error_check_upper = 0;  ///< rad/m, against direct solves on the check grid
  double max_error_check_lower = 0;
  int n_points = 0;
  /// Certified cells (schema 2.0, pullbounds/cell_set.h; every one certified
  /// in a feasible class). open() has proven upper >= every upper cell and
  /// lower <= every lower cell on the whole interval, so
  /// upper.value(rho) >= omega_hi(rho) at EVERY rho.
  CellSet cells;
  /// What the fits are proven to dominate (schema 2.2; InnerCells for older
  /// tables): Outer adds the outer cells of the continuous object (docs/theory.md §10),
  /// same form, own grid; open() has proven the fits on the safe side of those
  /// too, so the fits bound every motion of the real (continuous) object's
  /// class as well as the discrete one's.
  Dominates dominates = Dominates::InnerCells;
  CellSet outer_cells;  ///< empty unless dominates == Outer
};

struct ContactEntry {
  Point2 contact;                    ///< body frame, m
  Point2 cop;                        ///< body frame, m
  std::vector<double> rho;           ///< sample grid, rad
  std::vector<BoundCurves> classes;  ///< in the table's class order
};

struct ObjectEntry {
  std::string name;
  std::vector<std::vector<Point2>> outline;  ///< polygons, body frame, CCW
  std::vector<Point2> support;               ///< body-frame support points
  double grid_spacing = 0;                   ///< m
  std::vector<ContactEntry> contacts;
};

class Table {
 public:
  static Table open(const std::string& path);

  int schema_major() const { return schema_major_; }
  int schema_minor() const { return schema_minor_; }
  const std::string& path() const { return path_; }
  const std::string& generator() const { return generator_; }
  const std::string& git_commit() const { return git_commit_; }
  const std::string& config_name() const { return config_name_; }
  const std::string& config_sha256() const { return config_sha256_; }
  const std::string& config_text() const { return config_text_; }
  const std::vector<std::string>& class_keys() const { return class_keys_; }
  const std::vector<ObjectEntry>& objects() const { return objects_; }

  /// Lookups throw TableError with the valid choices listed.
  const ObjectEntry& object(const std::string& name) const;
  const BoundCurves& curves(const std::string& object, size_t contact, const std::string& class_key) const;

 private:
  std::string path_, generator_, git_commit_, config_name_, config_sha256_, config_text_;
  int schema_major_ = 0, schema_minor_ = 0;
  std::vector<std::string> class_keys_;
  std::vector<ObjectEntry> objects_;
};

/// "fraction:0.25" -> "fraction_0.25"; other spellings unchanged.
std::string class_key_of(const std::string& class_spelling);

}  // namespace pullbounds
PULLBOUNDS_PUBLIC_END
