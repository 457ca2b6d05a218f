#include "table/geometry_writer.h"

#include "pullbounds_internal/sha256.h"
#include "pullbounds/build_info.h"
#include "pullbounds/table_schema.h"

namespace pullbounds::table {
namespace {

std::vector<double> flatten(const std::vector<geometry::Vec2>& pts) {
  std::vector<double> out;
  out.reserve(2 * pts.size());
  for (const auto& p : pts) {
    out.push_back(p.x());
    out.push_back(p.y());
  }
  return out;
}

void write_points(const h5::Node& g, const char* name, const std::vector<geometry::Vec2>& pts) {
  h5::write_doubles(g, name, flatten(pts), {pts.size(), 2});
}

}  // namespace

void write_provenance(const h5::Node& root, const config::Config& config, const char* format) {
  h5::write_attr(root, schema::kAttrFormat, std::string(format));
  h5::write_attr(root, schema::kAttrSchemaMajor, int64_t{schema::kMajor});
  h5::write_attr(root, schema::kAttrSchemaMinor, int64_t{schema::kMinor});
  h5::write_attr(root, schema::kAttrGenerator, std::string("pullbounds ") + version_string());
  h5::write_attr(root, schema::kAttrGitCommit, std::string(git_commit()));
  h5::write_attr(root, schema::kAttrConfigName, config.name);
  h5::write_attr(root, schema::kAttrConfigSha256, io::sha256_hex(config.text));
  h5::write_attr(root, schema::kAttrUnits, std::string(schema::kUnits));
  h5::write_attr(root, schema::kAttrConventions, std::string(schema::kConventions));
  std::string classes;
  for (const auto& c : config.classes) classes += (classes.empty() ? "" : ",") + c.key();
  h5::write_attr(root, schema::kAttrClasses, classes);
  h5::write_string_dataset(root, schema::kConfigText, config.text);
}

void write_object_geometry(const h5::Node& g, const model::ObjectModel& model) {
  const config::ObjectSpec& spec = model.spec;
  std::vector<geometry::Vec2> vertices;
  std::vector<int32_t> offsets{0};
  for (const auto& poly : spec.outline) {
    vertices.insert(vertices.end(), poly.vertices.begin(), poly.vertices.end());
    offsets.push_back(static_cast<int32_t>(vertices.size()));
  }
  write_points(g, schema::kOutlineVertices, vertices);
  h5::write_ints(g, schema::kOutlineOffsets, offsets, {offsets.size()});
  write_points(g, schema::kSupport, model.support);
  write_points(g, schema::kContacts, spec.contacts);
  write_points(g, schema::kCops, spec.cops);
  h5::write_attr(g, schema::kAttrGridSpacing, spec.grid_spacing);
  h5::write_attr(g, schema::kAttrOutlineType, spec.outline_type);
  h5::write_attr(g, schema::kAttrCopRule, std::string(config::to_string(spec.cop_rule)));
  h5::write_attr(g, schema::kAttrPressPullWeight, spec.press_pull_weight);
  h5::write_attr(g, schema::kAttrPeshkinDiscVertices, int64_t{spec.peshkin.vertices});
  h5::write_attr(g, schema::kAttrPeshkinGridSpacing, spec.peshkin.grid_spacing);
}

}  // namespace pullbounds::table
