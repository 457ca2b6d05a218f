#include "simulate/table_contact.h"

namespace pullbounds::simulate {

TableContact::TableContact(const ObjectEntry& object, size_t k, const std::string& class_key) {
  const ContactEntry& c = object.contacts.at(k);
  support.reserve(object.support.size());
  for (const Point2& p : object.support) support.emplace_back(p.x, p.y);
  contact = Vec2(c.contact.x, c.contact.y);
  cop = Vec2(c.cop.x, c.cop.y);
  constraints = class_constraints(class_key, cop, support.size());
}

PressureDistribution TableContact::distribution(const DistributionSpec& spec) const {
  return make_distribution(support, constraints, spec);
}

TrueMotion TableContact::motion(const DistributionSpec& spec) const {
  return TrueMotion(support, distribution(spec), contact, cop);
}

}  // namespace pullbounds::simulate
