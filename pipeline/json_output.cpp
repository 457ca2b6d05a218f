#include "json_output.h"

#include "cli.h"
#include "pullbounds/angles.h"

namespace pullbounds::cli {

std::string JsonObject::num(double v) const { return json_number(v, significant_); }

JsonObject& JsonObject::raw(const std::string& key, const std::string& json) {
  body_ += (body_.empty() ? "" : ",") + json_string(key) + ":" + json;
  return *this;
}
JsonObject& JsonObject::number(const std::string& key, double value) { return raw(key, num(value)); }
JsonObject& JsonObject::number_or_null(const std::string& key, bool present, double value) {
  return raw(key, present ? num(value) : "null");
}
JsonObject& JsonObject::integer(const std::string& key, long long value) { return raw(key, std::to_string(value)); }
JsonObject& JsonObject::boolean(const std::string& key, bool value) { return raw(key, value ? "true" : "false"); }
JsonObject& JsonObject::string(const std::string& key, const std::string& value) { return raw(key, json_string(value)); }
JsonObject& JsonObject::point(const std::string& key, double x, double y) {
  return raw(key, "[" + num(x) + "," + num(y) + "]");
}

std::string to_json(const BoundQuery& q, const mechanics::SupportSet& set, const solve::BoundResult& r,
                    const std::optional<OuterQuery>& outer) {
  const bool ok = r.status == solve::BoundStatus::Ok;
  JsonObject js;
  js.string("object", q.object)
      .raw("contact_index", q.contact_index >= 0 ? std::to_string(q.contact_index) : "null")
      .string("class", q.bound_class.to_string())
      .string("class_key", q.bound_class.key())
      .number("rho", q.rho)
      .string("solver", solve::to_string(q.method))
      .string("status", solve::to_string(r.status))
      .number_or_null("omega_lo", ok, r.omega_lo)
      .number_or_null("omega_hi", ok, r.omega_hi)
      .string("units", "rad/m")
      .integer("n_points", static_cast<long long>(set.points.size()))
      .point("cop", set.cop.x(), set.cop.y())
      .point("contact", set.contact.x(), set.contact.y())
      .number("tolerance", q.tolerance)
      .integer("evaluations", r.evaluations)
      .boolean("proven", r.proven)
      .integer("cover_lps", r.cover_lps)
      .integer("cover_certified", r.cover_certified)
      .integer("cover_moves", r.cover_moves)
      .number("seconds", q.seconds);
  if (!r.message.empty()) js.string("message", r.message);
  if (outer) {
    const solve::OuterResult& o = outer->result;
    js.string("outer_status", solve::to_string(o.status))
        .number_or_null("outer_lo", o.usable(), o.outer_lo)
        .number_or_null("outer_hi", o.usable(), o.outer_hi)
        .integer("outer_cells", static_cast<long long>(outer->cells))
        .number("outer_grid_spacing", outer->grid_spacing)
        .number("outer_tolerance", outer->tolerance)
        .integer("outer_evaluations", o.evaluations)
        .integer("outer_leaves", o.leaves)
        .number("outer_seconds", outer->seconds);
    if (!o.message.empty()) js.string("outer_message", o.message);
  }
  return js.str();
}

std::string to_json(const Plan& plan, const std::string& object, const std::string& class_key, const ObjectPose& goal) {
  JsonObject js(10);
  js.string("status", to_string(plan.status))
      .string("object", object)
      .string("class", class_key)
      .string("class_key", class_key)
      .number("planning_ms", plan.milliseconds)
      .integer("contacts_planned", static_cast<long long>(plan.candidates.size()));
  if (const ContactPlan* b = plan.best()) {
    const auto fin = b->guarantee.final_bounds();
    const double beta = b->theta_target - goal.psi;  // theta - psi of this contact (on the target branch)
    js.integer("contact", static_cast<long long>(b->contact))
        .number("cost", b->guaranteed_cost)
        .number("predicted_cost", b->ddp.cost)
        .string("ddp_status", to_string(b->ddp.status))
        .integer("ddp_iterations", b->ddp.iterations)
        .number("turning_radius_m", b->radius)
        .string("dubins_word", b->dubins_word)
        .number("length_m", b->guarantee.nodes.back().s)
        .number("theta_target", b->theta_target)
        .point("theta_interval", fin.lower, fin.upper)
        .point("psi_interval", fin.lower - beta, fin.upper - beta)
        .number("final_width_deg", fin.width() * 180.0 / kPi)
        .point("final_contact", b->guarantee.nodes.back().x, b->guarantee.nodes.back().y)
        .number("goal_deviation_deg", b->goal_deviation * 180.0 / kPi)
        .number("approach_length_m", b->approach_length)
        .number("position_error_mm", b->position_error * 1000.0)
        .string("clearance", b->clearance.message());
    if (plan.status != PlanStatus::Planned) js.string("message", plan.message);
  } else {
    js.string("message", plan.message);
  }
  js.string("units", "m, rad");
  return js.str();
}

}  // namespace pullbounds::cli
