#include "pullbounds_internal/cell_set_io.h"

#include "pullbounds/table.h"
#include "pullbounds/table_schema.h"

#include <cmath>
#include <sstream>

namespace pullbounds::h5 {

const CellSetNames kInnerCellNames{schema::kRhoCells, schema::kCellUpper, schema::kCellLower, schema::kCellKind,
                                   schema::kCellStatus};
const CellSetNames kOuterCellNames{schema::kOuterRhoCells, schema::kOuterUpper, schema::kOuterLower,
                                   schema::kOuterKind, schema::kOuterStatus};

namespace {

[[noreturn]] void fail(const Node& node, const std::string& name, const std::string& what) {
  throw TableError(node.where(name) + ": " + what);
}

std::vector<int32_t> codes(const Node& node, const char* name, size_t expected) {
  std::vector<int32_t> v = read_ints(node, name);
  if (expected != 0 && v.size() != expected)
    fail(node, name, "has " + std::to_string(v.size()) + " entries, expected " + std::to_string(expected));
  return v;
}

}  // namespace

std::vector<double> read_finite_doubles(const Node& node, const std::string& name, size_t rows, size_t cols) {
  std::vector<hsize_t> dims;
  std::vector<double> v = read_doubles(node, name, &dims);
  const bool shape_ok = cols == 0 ? (dims.size() == 1 && (rows == 0 || dims[0] == rows))
                                  : (dims.size() == 2 && dims[1] == cols && (rows == 0 || dims[0] == rows));
  if (!shape_ok) {
    std::ostringstream os;
    os << "wrong shape (";
    for (size_t i = 0; i < dims.size(); ++i) os << (i ? ", " : "") << dims[i];
    os << "), expected (" << (rows ? std::to_string(rows) : std::string("N")) << (cols ? ", " + std::to_string(cols) : "")
       << ")";
    fail(node, name, os.str());
  }
  for (size_t i = 0; i < v.size(); ++i)
    if (!std::isfinite(v[i])) fail(node, name, "element " + std::to_string(i) + " is not finite");
  return v;
}

void write_statuses(const Node& node, const char* name, const std::vector<BoundStatus>& status) {
  std::vector<int32_t> v(status.size());
  for (size_t i = 0; i < v.size(); ++i) v[i] = static_cast<int32_t>(status[i]);
  write_ints(node, name, v, {v.size()});
}

std::vector<BoundStatus> read_statuses(const Node& node, const char* name, size_t expected) {
  const std::vector<int32_t> v = codes(node, name, expected);
  std::vector<BoundStatus> out(v.size());
  for (size_t i = 0; i < v.size(); ++i) {
    if (v[i] < static_cast<int32_t>(BoundStatus::Ok) || v[i] > static_cast<int32_t>(BoundStatus::Failed))
      fail(node, name, "element " + std::to_string(i) + " = " + std::to_string(v[i]) +
                           ": a status is 0 (ok), 1 (infeasible class) or 2 (failed)");
    out[i] = static_cast<BoundStatus>(v[i]);
  }
  return out;
}

void write_cell_set(const Node& node, const CellSetNames& names, const CellSet& cells) {
  if (const std::string e = cells.shape_error(); !e.empty() || cells.empty())
    throw std::invalid_argument(node.where(names.rho) + ": cannot write cells: " + (e.empty() ? "no cells" : e));
  const hsize_t c = cells.size();
  write_doubles(node, names.rho, cells.rho, {c + 1});
  write_doubles(node, names.upper, cells.upper, {c, 2});
  write_doubles(node, names.lower, cells.lower, {c, 2});
  std::vector<int32_t> kind(cells.kind.size());
  for (size_t i = 0; i < kind.size(); ++i) kind[i] = static_cast<int32_t>(cells.kind[i]);
  write_ints(node, names.kind, kind, {c});
  write_statuses(node, names.status, cells.status);
}

CellSet read_cell_set(const Node& node, const CellSetNames& names) {
  CellSet s;
  s.rho = read_finite_doubles(node, names.rho, 0, 0);
  if (s.rho.size() < 2) fail(node, names.rho, "needs at least two nodes");
  for (size_t i = 0; i + 1 < s.rho.size(); ++i)
    if (!(s.rho[i + 1] > s.rho[i])) fail(node, names.rho, "must increase strictly");
  const size_t n = s.rho.size() - 1;
  s.upper = read_finite_doubles(node, names.upper, n, 2);
  s.lower = read_finite_doubles(node, names.lower, n, 2);
  const std::vector<int32_t> kind = codes(node, names.kind, n);
  s.kind.resize(n);
  for (size_t i = 0; i < n; ++i) {
    if (kind[i] < static_cast<int32_t>(CellKind::Constant) || kind[i] > static_cast<int32_t>(CellKind::Affine))
      fail(node, names.kind, "element " + std::to_string(i) + " = " + std::to_string(kind[i]) +
                                 ": a cell kind is 0 (constant), 1 (sine) or 2 (affine)");
    s.kind[i] = static_cast<CellKind>(kind[i]);
  }
  s.status = read_statuses(node, names.status, n);
  return s;
}

}  // namespace pullbounds::h5
