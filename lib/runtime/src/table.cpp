#include "pullbounds/table.h"
#include "pullbounds/angles.h"

#include "pullbounds/cell_domination.h"
#include "pullbounds/table_schema.h"
#include "pullbounds_internal/cell_set_io.h"
#include "pullbounds_internal/h5io.h"
#include "pullbounds_internal/sha256.h"
#include "pullbounds_internal/table_digest.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace pullbounds {
namespace {

[[noreturn]] void fail(const std::string& where, const std::string& what) { throw TableError(where + ": " + what); }

// Round-off allowed below a cell when proving domination, relative to 1 + max |sample|
// (the writer's fit::kSafetySlack is 1e-12; the reader allows a little more for
// the evaluation order of a different build).
constexpr double kDominationSlack = 1e-11;
// Samples against their own cells and fits: the samples are the outer sides
// of root brackets (a tolerance of ~1e-10 rad/m, moved outwards by the
// covering's steps), the cells and fits bound the truth: they may disagree by
// that much, never more than this (absolute plus relative to |omega|).
constexpr double kSampleSlack = 1e-8;
// rho and cell grids lie in [-pi, pi] up to this rounding.
constexpr double kRhoSlack = 1e-12;

double sample_slack(double omega) { return kSampleSlack * (1.0 + std::abs(omega)); }

// The cheap invariants of one class group that the schema implies (docs/theory.md §11):
// statuses consistent with feasibility, cells spanning the samples, samples
// inside their cells, fits on the safe side of their own samples.
void check_group_invariants(const h5::Node& kn, const ContactEntry& c, const BoundCurves& b) {
  for (size_t j = 0; j < b.status.size(); ++j) {
    const BoundStatus s = b.status[j];
    if (b.feasible ? s != BoundStatus::Ok : s != BoundStatus::InfeasibleClass)
      fail(kn.where(schema::kStatus), "status[" + std::to_string(j) + "] = " + std::to_string(static_cast<int32_t>(s)) +
                                          (b.feasible ? ": a feasible class has every sample solved (status 0)"
                                                      : ": an empty class (feasible = 0) has status 1 everywhere"));
  }
  if (!b.feasible) return;
  const CellSet& cells = b.cells;
  for (size_t k = 0; k < cells.size(); ++k)
    if (!cells.certified(k))
      fail(kn.where(schema::kCellStatus), "cell " + std::to_string(k) + " has status " +
                                              std::to_string(static_cast<int32_t>(cells.status[k])) + " in a feasible class");
  if (!(std::abs(cells.rho.front() - c.rho.front()) <= kRhoSlack && std::abs(cells.rho.back() - c.rho.back()) <= kRhoSlack))
    fail(kn.where(schema::kRhoCells), "the cells do not span the samples' rho range");
  size_t cell = 0;
  for (size_t j = 0; j < c.rho.size(); ++j) {
    const double r = c.rho[j];
    while (cell + 2 < cells.rho.size() && cells.rho[cell + 1] < r) ++cell;
    const double s = std::sin(r);
    const double up = cells.line_at(BoundSide::Upper, cell, s);
    const double lo = cells.line_at(BoundSide::Lower, cell, s);
    const double hi = b.omega_hi[j], low = b.omega_lo[j];
    if (hi < low - sample_slack(low))
      fail(kn.where(schema::kOmegaHi), "sample " + std::to_string(j) + ": omega_hi below omega_lo");
    if (hi > up + sample_slack(up) || low < lo - sample_slack(lo))
      fail(kn.where(schema::kOmegaHi), "sample " + std::to_string(j) + " (rho = " + std::to_string(r) +
                                           ") lies outside its certified cell");
    if (b.upper.value(r) < hi - sample_slack(hi) || b.lower.value(r) > low + sample_slack(low))
      fail(kn.where(schema::kUpper), "a fit is on the unsafe side of its own sample " + std::to_string(j) +
                                         " (rho = " + std::to_string(r) + ")");
  }
}

// Every child of `node` is one of `allowed` (extra groups or datasets would
// be read by no one, or by a reader that trusts them).
void check_children(const h5::Node& node, const std::vector<std::string>& allowed) {
  for (const std::string& name : h5::children(node))
    if (std::find(allowed.begin(), allowed.end(), name) == allowed.end())
      fail(node.where(name), "unexpected entry (not in the schema)");
}

std::vector<double> finite_doubles(const h5::Node& n, const std::string& name, size_t rows, size_t cols) {
  return h5::read_finite_doubles(n, name, rows, cols);
}

std::vector<Point2> points(const std::vector<double>& flat) {
  std::vector<Point2> out(flat.size() / 2);
  for (size_t i = 0; i < out.size(); ++i) out[i] = {flat[2 * i], flat[2 * i + 1]};
  return out;
}

FourierSeries read_series(const h5::Node& n, const std::string& name, FitMethod& method, double& err) {
  h5::Handle g = h5::open_group(n, name);
  const h5::Node gn{g.id(), n.file, n.path + "/" + name};
  check_children(gn, {schema::kCoeffA, schema::kCoeffB});
  FourierSeries s;
  s.a = finite_doubles(gn, schema::kCoeffA, 0, 0);
  s.b = finite_doubles(gn, schema::kCoeffB, s.a.size(), 0);
  if (s.a.empty()) fail(gn.where(schema::kCoeffA), "empty coefficient vector");
  if (h5::read_attr_int(gn, schema::kAttrOrder) != s.order())
    fail(gn.where("@order"), "does not match the coefficient count");
  // Required since schema 1.1; a missing one is an error, never a default.
  for (auto [attr, value] : {std::pair{schema::kAttrKinkZero, &s.kink_zero}, std::pair{schema::kAttrKinkPi, &s.kink_pi}}) {
    if (!h5::has_attr(gn, attr)) fail(gn.where(std::string("@") + attr), "required attribute is missing");
    *value = h5::read_attr_double(gn, attr);
    if (!std::isfinite(*value)) fail(gn.where(std::string("@") + attr), "is not finite");
  }
  try {
    method = parse_fit_method(h5::read_attr_string(gn, schema::kAttrFitMethod));
  } catch (const std::invalid_argument& e) {
    fail(gn.where(std::string("@") + schema::kAttrFitMethod), e.what());
  }
  err = h5::read_attr_double(gn, schema::kAttrErrorCheck);
  return s;
}

// The semantics that are cheap to prove (docs/theory.md §11): fits on the safe side of
// every certified cell over the whole interval, upper >= lower at the samples.
void verify_curves(const h5::Node& kn, const BoundCurves& b) {
  double scale = 1.0;
  for (double v : b.omega_hi) scale = std::max(scale, 1.0 + std::abs(v));
  for (double v : b.omega_lo) scale = std::max(scale, 1.0 + std::abs(v));
  DominationOptions o;
  o.slack = kDominationSlack * scale;
  o.max_failures = 1;
  const bool outer = b.dominates == Dominates::Outer;
  for (int pass = 0; pass < (outer ? 4 : 2); ++pass) {
    const bool up = pass % 2 == 0, outer_pass = pass >= 2;
    const DominationReport rep = check_domination(up ? b.upper : b.lower, up ? BoundSide::Upper : BoundSide::Lower,
                                                  outer_pass ? b.outer_cells : b.cells, o);
    if (!rep.ok) {
      std::ostringstream os;
      os.precision(17);
      os << "the " << (up ? "upper" : "lower") << " fit is not proven on the safe side of its "
         << (outer_pass ? "outer" : "certified") << " cells on rho in [" << rep.failures.front().rho_lo << ", "
         << rep.failures.front().rho_hi << "] (short by " << rep.failures.front().deficit
         << " rad/m): the table is damaged or was not built by pullbounds-fit";
      fail(kn.where(up ? schema::kUpper : schema::kLower), os.str());
    }
  }
  for (double r : std::vector<double>{-3.0, -2.0, -1.0, -0.5, 0.5, 1.0, 2.0, 3.0})
    if (b.upper.value(r) < b.lower.value(r) - o.slack)
      fail(kn.where(schema::kUpper), "the upper fit falls below the lower fit at rho = " + std::to_string(r));
}

// One class group: samples, statuses, cells, what the fits dominate and
// the fits, each checked as read, then the fits' proof (verify_curves) and
// the group's invariants.
BoundCurves read_class_group(const h5::Node& kn, const std::string& key, const ContactEntry& c, int schema_minor) {
  BoundCurves b;
  b.class_key = key;
  b.omega_lo = finite_doubles(kn, schema::kOmegaLo, c.rho.size(), 0);
  b.omega_hi = finite_doubles(kn, schema::kOmegaHi, c.rho.size(), 0);
  const int64_t feasible = h5::read_attr_int(kn, schema::kAttrFeasible);
  if (feasible != 0 && feasible != 1)
    fail(kn.where(std::string("@") + schema::kAttrFeasible), "is " + std::to_string(feasible) + ": must be 0 or 1");
  b.feasible = feasible == 1;
  b.status = h5::read_statuses(kn, schema::kStatus, c.rho.size());
  b.n_points = static_cast<int>(h5::read_attr_int(kn, schema::kAttrNPoints));
  b.cells = h5::read_cell_set(kn, h5::kInnerCellNames);
  if (schema_minor >= 2) {
    // Required from 2.2 on: never a default.
    if (!h5::has_attr(kn, schema::kAttrDominates))
      fail(kn.where(std::string("@") + schema::kAttrDominates), "required attribute is missing");
    const std::string dominates = h5::read_attr_string(kn, schema::kAttrDominates);
    try {
      b.dominates = parse_dominates(dominates);
    } catch (const std::invalid_argument&) {
      fail(kn.where(std::string("@") + schema::kAttrDominates), "is '" + dominates + "': must be inner_cells or outer");
    }
  }
  if (b.dominates == Dominates::Outer) b.outer_cells = h5::read_cell_set(kn, h5::kOuterCellNames);
  {
    std::vector<std::string> allowed{schema::kOmegaLo,   schema::kOmegaHi,    schema::kStatus,
                                     schema::kRhoCells,  schema::kCellUpper,  schema::kCellLower,
                                     schema::kCellStatus, schema::kCellKind};
    if (b.feasible) allowed.insert(allowed.end(), {schema::kUpper, schema::kLower});
    if (b.dominates == Dominates::Outer)
      allowed.insert(allowed.end(), {schema::kOuterRhoCells, schema::kOuterUpper, schema::kOuterLower,
                                     schema::kOuterStatus, schema::kOuterKind});
    check_children(kn, allowed);
  }
  if (b.feasible) {
    FitMethod lower_method = FitMethod::Conservative;
    b.upper = read_series(kn, schema::kUpper, b.fit_method, b.max_error_check_upper);
    b.lower = read_series(kn, schema::kLower, lower_method, b.max_error_check_lower);
    if (lower_method != b.fit_method)
      fail(kn.where(schema::kLower), std::string("@method is ") + to_string(lower_method) + ", the upper fit's " +
                                         to_string(b.fit_method) + ": one method per class");
    verify_curves(kn, b);
  }
  check_group_invariants(kn, c, b);
  return b;
}

}  // namespace

std::string class_key_of(const std::string& spelling) {
  std::string s = spelling;
  const auto colon = s.find(':');
  if (colon != std::string::npos) s[colon] = '_';
  return s;
}

Table Table::open(const std::string& path) {
  Table t;
  t.path_ = path;
  try {
    h5::File file = h5::File::open_read(path);
    const h5::Node root = file.root();
    if (!h5::has_attr(root, schema::kAttrFormat) || h5::read_attr_string(root, schema::kAttrFormat) != schema::kFormatTable)
      fail(path, "not a pullbounds table (attribute 'format' is not '" + std::string(schema::kFormatTable) + "')");
    t.schema_major_ = static_cast<int>(h5::read_attr_int(root, schema::kAttrSchemaMajor));
    t.schema_minor_ = static_cast<int>(h5::read_attr_int(root, schema::kAttrSchemaMinor));
    if (t.schema_major_ != schema::kMajor)
      fail(path, "schema_major = " + std::to_string(t.schema_major_) + ": this reader supports schema " +
                     std::to_string(schema::kMajor) + ".x (rebuild the table or update pullbounds)");
    // Integrity first (docs/theory.md §11): nothing is read as numbers before the digest matches.
    if (!h5::has_attr(root, schema::kAttrDigest))
      fail(path + ":/@" + schema::kAttrDigest, "required attribute is missing (not a schema-2 table, or damaged)");
    const std::string stored = h5::read_attr_string(root, schema::kAttrDigest);
    const std::string actual = h5::content_digest(root);
    if (stored != actual)
      fail(path, "content digest mismatch (stored " + stored.substr(0, 12) + "..., computed " + actual.substr(0, 12) +
                     "...): the file was changed after pullbounds-fit wrote it");
    // No soft, external or duplicate links: one name per object, inside this file.
    h5::check_plain_links(root);
    if (h5::read_attr_string(root, schema::kAttrUnits) != schema::kUnits)
      fail(path + ":/@" + schema::kAttrUnits, "is not this schema's units string");
    if (h5::read_attr_string(root, schema::kAttrConventions) != schema::kConventions)
      fail(path + ":/@" + schema::kAttrConventions, "is not this schema's conventions string");
    t.generator_ = h5::read_attr_string(root, schema::kAttrGenerator);
    t.git_commit_ = h5::read_attr_string(root, schema::kAttrGitCommit);
    t.config_name_ = h5::read_attr_string(root, schema::kAttrConfigName);
    t.config_sha256_ = h5::read_attr_string(root, schema::kAttrConfigSha256);
    t.config_text_ = h5::read_string_dataset(root, schema::kConfigText);
    if (io::sha256_hex(t.config_text_) != t.config_sha256_)
      fail(path + ":/@" + schema::kAttrConfigSha256, "does not match the embedded config_text (one of them was edited)");
    std::stringstream ks(h5::read_attr_string(root, schema::kAttrClasses));
    for (std::string k; std::getline(ks, k, ',');) t.class_keys_.push_back(k);
    if (t.class_keys_.empty()) fail(path + ":/@classes", "no classes listed");
    for (size_t i = 0; i < t.class_keys_.size(); ++i)
      for (size_t j = 0; j < i; ++j)
        if (t.class_keys_[i] == t.class_keys_[j]) fail(path + ":/@classes", "class '" + t.class_keys_[i] + "' listed twice");

    check_children(root, {schema::kConfigText, schema::kObjects});
    h5::Handle objects = h5::open_group(root, schema::kObjects);
    const h5::Node on{objects.id(), path, std::string("/") + schema::kObjects};
    for (const std::string& name : h5::children(on)) {
      h5::Handle og = h5::open_group(on, name);
      const h5::Node obn{og.id(), path, on.path + "/" + name};
      ObjectEntry obj;
      obj.name = name;
      obj.grid_spacing = h5::read_attr_double(obn, schema::kAttrGridSpacing);
      const auto verts = points(finite_doubles(obn, schema::kOutlineVertices, 0, 2));
      const auto offsets = h5::read_ints(obn, schema::kOutlineOffsets);
      if (offsets.size() < 2 || offsets.front() != 0 || static_cast<size_t>(offsets.back()) != verts.size())
        fail(obn.where(schema::kOutlineOffsets), "must start at 0 and end at the vertex count");
      for (size_t p = 0; p + 1 < offsets.size(); ++p) {
        if (offsets[p + 1] - offsets[p] < 3) fail(obn.where(schema::kOutlineOffsets), "a polygon with fewer than 3 vertices");
        if (offsets[p] < 0 || offsets[p + 1] < offsets[p] || static_cast<size_t>(offsets[p + 1]) > verts.size())
          fail(obn.where(schema::kOutlineOffsets), "offsets out of range");
        obj.outline.emplace_back(verts.begin() + offsets[p], verts.begin() + offsets[p + 1]);
      }
      obj.support = points(finite_doubles(obn, schema::kSupport, 0, 2));
      if (obj.support.empty()) fail(obn.where(schema::kSupport), "no support points");
      const auto contacts = points(finite_doubles(obn, schema::kContacts, 0, 2));
      const auto cops = points(finite_doubles(obn, schema::kCops, contacts.size(), 2));
      if (contacts.empty()) fail(obn.where(schema::kContacts), "no contacts");
      {
        std::vector<std::string> allowed{schema::kContacts, schema::kCops, schema::kOutlineOffsets,
                                         schema::kOutlineVertices, schema::kSupport};
        for (size_t k = 0; k < contacts.size(); ++k) allowed.push_back(schema::contact_group(k));
        check_children(obn, allowed);
      }
      for (size_t k = 0; k < contacts.size(); ++k) {
        const std::string cname = schema::contact_group(k);
        h5::Handle cg = h5::open_group(obn, cname);
        const h5::Node cn{cg.id(), path, obn.path + "/" + cname};
        ContactEntry c;
        const auto cp = finite_doubles(cn, schema::kContact, 2, 0);
        const auto cop = finite_doubles(cn, schema::kCop, 2, 0);
        c.contact = {cp[0], cp[1]};
        c.cop = {cop[0], cop[1]};
        // The group's own records must be the object's, in order (a group
        // moved, swapped or edited would give one contact another's bounds).
        if (cp[0] != contacts[k].x || cp[1] != contacts[k].y)
          fail(cn.where(schema::kContact), "differs from the object's contacts[" + std::to_string(k) + "]");
        if (cop[0] != cops[k].x || cop[1] != cops[k].y)
          fail(cn.where(schema::kCop), "differs from the object's cops[" + std::to_string(k) + "]");
        c.rho = finite_doubles(cn, schema::kRho, 0, 0);
        if (c.rho.size() < 2) fail(cn.where(schema::kRho), "needs at least two samples");
        for (size_t i = 0; i < c.rho.size(); ++i) {
          if (!(c.rho[i] >= -kPi - kRhoSlack && c.rho[i] <= kPi + kRhoSlack))
            fail(cn.where(schema::kRho), "element " + std::to_string(i) + " lies outside [-pi, pi]");
          if (i > 0 && !(c.rho[i] > c.rho[i - 1])) fail(cn.where(schema::kRho), "must increase strictly");
        }
        {
          std::vector<std::string> allowed{schema::kContact, schema::kCop, schema::kRho};
          allowed.insert(allowed.end(), t.class_keys_.begin(), t.class_keys_.end());
          check_children(cn, allowed);
        }
        for (const std::string& key : t.class_keys_) {
          h5::Handle kg = h5::open_group(cn, key);
          const h5::Node kn{kg.id(), path, cn.path + "/" + key};
          c.classes.push_back(read_class_group(kn, key, c, t.schema_minor_));
        }
        obj.contacts.push_back(std::move(c));
      }
      t.objects_.push_back(std::move(obj));
    }
  } catch (const TableError&) {
    throw;
  } catch (const std::exception& e) {
    throw TableError(e.what());
  }
  return t;
}

const ObjectEntry& Table::object(const std::string& name) const {
  std::string names;
  for (const auto& o : objects_) {
    if (o.name == name) return o;
    names += (names.empty() ? "" : ", ") + o.name;
  }
  throw TableError(path_ + ": no object '" + name + "' (has: " + names + ")");
}

const BoundCurves& Table::curves(const std::string& object_name, size_t contact, const std::string& class_key) const {
  const ObjectEntry& o = object(object_name);
  if (contact >= o.contacts.size())
    throw TableError(path_ + ": object '" + object_name + "' has contacts 0.." + std::to_string(o.contacts.size() - 1));
  const std::string key = class_key_of(class_key);
  std::string keys;
  for (const auto& c : o.contacts[contact].classes) {
    if (c.class_key == key) return c;
    keys += (keys.empty() ? "" : ", ") + c.class_key;
  }
  throw TableError(path_ + ": no class '" + class_key + "' (has: " + keys + ")");
}

}  // namespace pullbounds
