#include "model/object_model.h"

#include "geometry/discretize.h"

namespace pullbounds::model {

mechanics::SupportSet ObjectModel::support_set(size_t contact,
                                               const mechanics::BoundClass& bound_class) const {
  return mechanics::make_support_set(support, spec.outline, spec.contacts.at(contact), spec.cops.at(contact),
                                     bound_class, spec.peshkin);
}

namespace {
bool same_region(const geometry::Region& a, const geometry::Region& b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i) {
    if (a[i].vertices.size() != b[i].vertices.size()) return false;
    for (size_t j = 0; j < a[i].vertices.size(); ++j)
      if (a[i].vertices[j] != b[i].vertices[j]) return false;
  }
  return true;
}
}  // namespace

ObjectModel build_model(const config::ObjectSpec& spec) {
  // A config's objects carry their support already (discretised once, by the
  // reader) for the outline and grid spacing read; a spec built by hand, or
  // edited since, is discretised here.
  const bool current = !spec.support.empty() && spec.support_grid_spacing == spec.grid_spacing &&
                       same_region(spec.support_outline, spec.outline);
  return ObjectModel{spec, current ? spec.support : geometry::discretize_support(spec.outline, spec.grid_spacing)};
}

std::vector<ObjectModel> build_models(const config::Config& config) {
  std::vector<ObjectModel> out;
  out.reserve(config.objects.size());
  for (const auto& o : config.objects) out.push_back(build_model(o));
  return out;
}

}  // namespace pullbounds::model
