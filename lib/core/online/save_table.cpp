#include "online/save_table.h"

#include "config/config.h"
#include "model/object_model.h"
#include "sweep/sweep.h"

#include <cmath>
#include <cstdio>
#include <set>
#include <sstream>
#include <stdexcept>

namespace pullbounds::online {
namespace {

std::string num(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

std::string point(const Vec2& p) { return "[" + num(p.x()) + ", " + num(p.y()) + "]"; }

// A YAML double-quoted scalar: the name may hold any printable text.
std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

}  // namespace

std::string table_config(const Object& object, const std::vector<Vec2>& contacts,
                         const std::vector<mechanics::BoundClass>& classes, const SaveTableRequest& r) {
  if (object.outline().size() != 1)
    throw std::invalid_argument("save_table: the object has " + std::to_string(object.outline().size()) +
                                " polygons; a table's object has one outline polygon");
  if (r.name.empty() || r.name.size() > 200)
    throw std::invalid_argument("save_table: name must have 1..200 characters");
  for (char c : r.name)
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f)
      throw std::invalid_argument("save_table: name must not contain control characters");
  if (contacts.empty() || contacts.size() > 1000)
    throw std::invalid_argument("save_table: contacts: give 1..1000 contact points");
  if (classes.empty() || classes.size() > 16) throw std::invalid_argument("save_table: classes: give 1..16 classes");
  std::set<std::string> keys;
  for (const auto& c : classes)
    if (!keys.insert(c.key()).second)
      throw std::invalid_argument("save_table: classes: '" + c.to_string() + "' is given twice");
  if (r.samples < 5 || r.samples > 100001 || r.samples % 2 == 0)
    throw std::invalid_argument("save_table: samples must be odd and in [5, 100001]");
  if (r.check_factor < 1 || r.check_factor > 16) throw std::invalid_argument("save_table: check_factor must be in 1..16");
  if (!(r.fit_tolerance > 0 && r.fit_tolerance <= 1e3))
    throw std::invalid_argument("save_table: fit_tolerance must be in (0, 1000] rad/m");
  if (r.max_order < 1 || r.max_order > 200) throw std::invalid_argument("save_table: max_order must be in 1..200");
  if (!(r.tolerance >= 1e-14 && r.tolerance <= 1)) throw std::invalid_argument("save_table: tolerance must be in [1e-14, 1] rad/m");
  for (size_t k = 0; k < contacts.size(); ++k) {
    try {
      (void)object.cop(contacts[k]);  // the contact and CoP rules, as the config will check them
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument("save_table: contacts[" + std::to_string(k) + "]: " + e.what());
    }
  }
  const ObjectOptions& o = object.options();
  std::ostringstream y;
  y << "# Written by Object.save_table (pullbounds online::save_table): one object, its contacts as points.\n"
    << "name: " << quoted(r.name) << "\n"
    << "rho: {count: " << r.samples << "}\n"
    << "classes: [";
  for (size_t c = 0; c < classes.size(); ++c) y << (c ? ", " : "") << quoted(classes[c].to_string());
  y << "]\n"
    << "solver: {method: fast, tolerance: " << num(r.tolerance) << "}\n"
    << "fit: {method: conservative, tolerance: " << num(r.fit_tolerance) << ", max_order: " << r.max_order
    << ", check_factor: " << r.check_factor << "}\n"
    << "objects:\n"
    << "  - name: " << quoted(r.name) << "\n"
    << "    grid_spacing: " << num(o.grid_spacing) << "\n";
  switch (o.cop.rule) {
    case CopChoice::Rule::Centroid: y << "    cop: {rule: centroid}\n"; break;
    case CopChoice::Rule::Point: y << "    cop: {rule: point, point: " << point(o.cop.point) << "}\n"; break;
    case CopChoice::Rule::PressPull: y << "    cop: {rule: press_pull, weight: " << num(o.cop.weight) << "}\n"; break;
  }
  y << "    peshkin: {disc_vertices: " << o.peshkin.vertices << ", grid_spacing: " << num(o.peshkin.grid_spacing) << "}\n"
    << "    contacts: {rule: points, points: [";
  for (size_t k = 0; k < contacts.size(); ++k) y << (k ? ", " : "") << point(contacts[k]);
  y << "]}\n"
    << "    outline:\n"
    << "      type: polygon\n"
    << "      vertices: [";
  const auto& v = object.outline()[0].vertices;
  for (size_t i = 0; i < v.size(); ++i) y << (i ? ", " : "") << point(v[i]);
  y << "]\n";
  return y.str();
}

fit::FitSummary save_table(const Object& object, const std::string& path, const std::vector<Vec2>& contacts,
                               const std::vector<mechanics::BoundClass>& classes, const SaveTableRequest& request) {
  if (request.threads < 0 || request.threads > 1024) throw std::invalid_argument("save_table: threads must be in 0..1024");
  const std::string text = table_config(object, contacts, classes, request);
  // The config's own checks run again (the path names the origin in messages).
  const config::Config cfg = config::parse_config(text, "<save_table " + request.name + ">");
  const auto models = model::build_models(cfg);
  const sweep::SweepResult sweep = sweep::run_sweep(cfg, models, sweep::Shard{}, request.threads);
  const fit::SweepFits fits = fit::fit_sweep(cfg, sweep, request.threads);
  table::write_table(cfg, models, sweep, fits, path);
  return fits.summary;
}

}  // namespace pullbounds::online
