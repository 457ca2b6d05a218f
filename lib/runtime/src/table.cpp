#include "pullbounds/table.h"

#include "pullbounds/cell_domination.h"
#include "pullbounds/table_schema.h"
#include "pullbounds_internal/h5io.h"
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

std::vector<double> finite_doubles(const h5::Node& n, const std::string& name, size_t rows, size_t cols) {
  std::vector<hsize_t> dims;
  std::vector<double> v = h5::read_doubles(n, name, &dims);
  const bool shape_ok = cols == 0 ? (dims.size() == 1 && (rows == 0 || dims[0] == rows))
                                  : (dims.size() == 2 && dims[1] == cols && (rows == 0 || dims[0] == rows));
  if (!shape_ok) {
    std::ostringstream os;
    os << "wrong shape (";
    for (size_t i = 0; i < dims.size(); ++i) os << (i ? ", " : "") << dims[i];
    os << "), expected (" << (rows ? std::to_string(rows) : std::string("N")) << (cols ? ", " + std::to_string(cols) : "") << ")";
    fail(n.where(name), os.str());
  }
  for (size_t i = 0; i < v.size(); ++i)
    if (!std::isfinite(v[i])) fail(n.where(name), "element " + std::to_string(i) + " is not finite");
  return v;
}

std::vector<Point2> points(const std::vector<double>& flat) {
  std::vector<Point2> out(flat.size() / 2);
  for (size_t i = 0; i < out.size(); ++i) out[i] = {flat[2 * i], flat[2 * i + 1]};
  return out;
}

FourierSeries read_series(const h5::Node& n, const std::string& name, std::string& method, double& err) {
  h5::Handle g = h5::open_group(n, name);
  const h5::Node gn{g.id(), n.file, n.path + "/" + name};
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
  method = h5::read_attr_string(gn, schema::kAttrFitMethod);
  err = h5::read_attr_double(gn, schema::kAttrErrorCheck);
  return s;
}

// One set of cells (the certified ones, or the outer ones of schema 2.2): a
// strictly increasing grid of >= 2 nodes, finite (C, 2) certificates and one
// status per cell.
struct CellNames {
  const char *rho, *upper, *lower, *status;
};
void read_cells(const h5::Node& kn, const CellNames& names, std::vector<double>& rho, std::vector<double>& upper,
                std::vector<double>& lower, std::vector<int32_t>& status) {
  rho = finite_doubles(kn, names.rho, 0, 0);
  if (rho.size() < 2) fail(kn.where(names.rho), "needs at least two nodes");
  for (size_t i = 0; i + 1 < rho.size(); ++i)
    if (!(rho[i + 1] > rho[i])) fail(kn.where(names.rho), "must increase strictly");
  const size_t n = rho.size() - 1;
  upper = finite_doubles(kn, names.upper, n, 2);
  lower = finite_doubles(kn, names.lower, n, 2);
  status = h5::read_ints(kn, names.status);
  if (status.size() != n) fail(kn.where(names.status), std::string("does not match ") + names.rho);
}

// The semantics that are cheap to prove (SPEC 11): fits on the safe side of
// every certified cell over the whole interval, upper >= lower at the samples.
void verify_curves(const h5::Node& kn, const BoundCurves& b) {
  double scale = 1.0;
  for (double v : b.omega_hi) scale = std::max(scale, 1.0 + std::abs(v));
  for (double v : b.omega_lo) scale = std::max(scale, 1.0 + std::abs(v));
  DominationOptions o;
  o.slack = kDominationSlack * scale;
  o.max_failures = 1;
  const bool outer = b.dominates == schema::kDominatesOuter;
  for (int pass = 0; pass < (outer ? 4 : 2); ++pass) {
    const bool up = pass % 2 == 0, outer_pass = pass >= 2;
    const CellTable cells = outer_pass
                                ? CellTable{&b.outer_cell_rho, up ? &b.outer_cell_upper : &b.outer_cell_lower,
                                            &b.outer_cell_status}
                                : CellTable{&b.cell_rho, up ? &b.cell_upper : &b.cell_lower, &b.cell_status};
    const DominationReport rep = check_domination(up ? b.upper : b.lower, up ? BoundSide::Upper : BoundSide::Lower, cells, o);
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
    // Integrity first (SPEC 11): nothing is read as numbers before the digest matches.
    if (!h5::has_attr(root, schema::kAttrDigest))
      fail(path + ":/@" + schema::kAttrDigest, "required attribute is missing (not a schema-2 table, or damaged)");
    const std::string stored = h5::read_attr_string(root, schema::kAttrDigest);
    const std::string actual = h5::content_digest(root);
    if (stored != actual)
      fail(path, "content digest mismatch (stored " + stored.substr(0, 12) + "..., computed " + actual.substr(0, 12) +
                     "...): the file was changed after pullbounds-fit wrote it");
    t.generator_ = h5::read_attr_string(root, schema::kAttrGenerator);
    t.git_commit_ = h5::read_attr_string(root, schema::kAttrGitCommit);
    t.config_name_ = h5::read_attr_string(root, schema::kAttrConfigName);
    t.config_sha256_ = h5::read_attr_string(root, schema::kAttrConfigSha256);
    t.config_text_ = h5::read_string_dataset(root, schema::kConfigText);
    std::stringstream ks(h5::read_attr_string(root, schema::kAttrClasses));
    for (std::string k; std::getline(ks, k, ',');) t.class_keys_.push_back(k);
    if (t.class_keys_.empty()) fail(path + ":/@classes", "no classes listed");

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
      for (size_t p = 0; p + 1 < offsets.size(); ++p) {
        if (offsets[p] < 0 || offsets[p + 1] < offsets[p] || static_cast<size_t>(offsets[p + 1]) > verts.size())
          fail(obn.where(schema::kOutlineOffsets), "offsets out of range");
        obj.outline.emplace_back(verts.begin() + offsets[p], verts.begin() + offsets[p + 1]);
      }
      obj.support = points(finite_doubles(obn, schema::kSupport, 0, 2));
      const auto contacts = points(finite_doubles(obn, schema::kContacts, 0, 2));
      for (size_t k = 0; k < contacts.size(); ++k) {
        const std::string cname = schema::contact_group(k);
        h5::Handle cg = h5::open_group(obn, cname);
        const h5::Node cn{cg.id(), path, obn.path + "/" + cname};
        ContactEntry c;
        const auto cp = finite_doubles(cn, schema::kContact, 2, 0);
        const auto cop = finite_doubles(cn, schema::kCop, 2, 0);
        c.contact = {cp[0], cp[1]};
        c.cop = {cop[0], cop[1]};
        c.rho = finite_doubles(cn, schema::kRho, 0, 0);
        for (const std::string& key : t.class_keys_) {
          h5::Handle kg = h5::open_group(cn, key);
          const h5::Node kn{kg.id(), path, cn.path + "/" + key};
          BoundCurves b;
          b.class_key = key;
          b.omega_lo = finite_doubles(kn, schema::kOmegaLo, c.rho.size(), 0);
          b.omega_hi = finite_doubles(kn, schema::kOmegaHi, c.rho.size(), 0);
          b.feasible = h5::read_attr_int(kn, schema::kAttrFeasible) != 0;
          b.n_points = static_cast<int>(h5::read_attr_int(kn, schema::kAttrNPoints));
          read_cells(kn, {schema::kRhoCells, schema::kCellUpper, schema::kCellLower, schema::kCellStatus}, b.cell_rho,
                     b.cell_upper, b.cell_lower, b.cell_status);
          if (t.schema_minor_ >= 2) {
            // Required from 2.2 on: never a default.
            if (!h5::has_attr(kn, schema::kAttrDominates))
              fail(kn.where(std::string("@") + schema::kAttrDominates), "required attribute is missing");
            b.dominates = h5::read_attr_string(kn, schema::kAttrDominates);
            if (b.dominates != schema::kDominatesInner && b.dominates != schema::kDominatesOuter)
              fail(kn.where(std::string("@") + schema::kAttrDominates),
                   "is '" + b.dominates + "': must be inner_cells or outer");
          }
          if (b.dominates == schema::kDominatesOuter)
            read_cells(kn, {schema::kOuterRhoCells, schema::kOuterUpper, schema::kOuterLower, schema::kOuterStatus},
                       b.outer_cell_rho, b.outer_cell_upper, b.outer_cell_lower, b.outer_cell_status);
          if (b.feasible) {
            b.upper = read_series(kn, schema::kUpper, b.fit_method, b.max_error_check_upper);
            b.lower = read_series(kn, schema::kLower, b.fit_method, b.max_error_check_lower);
            verify_curves(kn, b);
          }
          c.classes.push_back(std::move(b));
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
