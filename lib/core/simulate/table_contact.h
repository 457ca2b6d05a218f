#pragma once
// One contact of a table's object as the true-motion simulator takes it: the
// support points, the contact and the CoP (body frame, m) and one class's
// constraints (simulate/pressure_distribution.h). motion() draws one
// distribution of the class and returns its true motion (true_motion.h).
// What the experiments, `pullbounds-simulate` and the tests all build before
// they simulate. Thread-safe after construction (const).

#include "pullbounds/table.h"
#include "simulate/pressure_distribution.h"
#include "simulate/true_motion.h"

#include <string>
#include <vector>

namespace pullbounds::simulate {

struct TableContact {
  // class_key as the table spells it ("exact", "fraction_0.25", ...). Throws
  // std::out_of_range for a contact index the object does not have.
  TableContact(const ObjectEntry& object, size_t contact, const std::string& class_key);

  PressureDistribution distribution(const DistributionSpec& spec) const;
  TrueMotion motion(const DistributionSpec& spec) const;

  std::vector<Vec2> support;
  Vec2 contact, cop;
  ClassConstraints constraints;
};

}  // namespace pullbounds::simulate
