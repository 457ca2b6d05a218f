#include "model/object_model.h"

#include "geometry/discretize.h"

namespace pullbounds::model {

mechanics::SupportSet ObjectModel::support_set(size_t contact,
                                               const mechanics::BoundClass& bound_class) const {
  return mechanics::make_support_set(support, spec.outline, spec.contacts.at(contact), spec.cops.at(contact),
                                     bound_class, spec.peshkin);
}

ObjectModel build_model(const config::ObjectSpec& spec) {
  // A config's objects carry their support already (discretised once, by the
  // reader); a spec built by hand is discretised here.
  return ObjectModel{spec, spec.support.empty() ? geometry::discretize_support(spec.outline, spec.grid_spacing)
                                                : spec.support};
}

std::vector<ObjectModel> build_models(const config::Config& config) {
  std::vector<ObjectModel> out;
  out.reserve(config.objects.size());
  for (const auto& o : config.objects) out.push_back(build_model(o));
  return out;
}

}  // namespace pullbounds::model
