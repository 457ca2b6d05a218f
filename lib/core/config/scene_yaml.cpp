#include "config/scene_yaml.h"

#include "config/yaml_reader.h"
#include "geometry/polygon_validity.h"

namespace pullbounds::config {

namespace {
constexpr size_t kMaxSceneBytes = size_t{16} << 20;
}

Scene load_scene(const std::string& path) { return parse_scene(read_yaml_text(path, kMaxSceneBytes, "scene"), path); }

Scene parse_scene(const std::string& text, const std::string& path) {
  const YamlReader r(path);
  const YAML::Node root = parse_one_document(text, path, "scene");
  r.require_map(root, "(root)");
  r.check_keys(root, "", {"obstacles", "finger_radius", "workspace"});
  Scene s;
  const YAML::Node obstacles = root["obstacles"];
  if (!obstacles) r.fail(root, "obstacles", "required: a list of polygons [[x, y], ...] (m)");
  r.require_sequence(obstacles, "obstacles");
  if (obstacles.size() > Scene::kMaxObstacles)
    r.fail(obstacles, "obstacles", "at most " + std::to_string(Scene::kMaxObstacles) + " polygons");
  for (size_t k = 0; k < obstacles.size(); ++k) {
    const std::string key = "obstacles[" + std::to_string(k) + "]";
    r.require_sequence(obstacles[k], key);
    if (obstacles[k].size() > Scene::kMaxVertices)
      r.fail(obstacles[k], key, "at most " + std::to_string(Scene::kMaxVertices) + " vertices");
    const std::vector<Vec2> pts = r.points(obstacles[k], key);
    geometry::Polygon poly;
    for (const Vec2& p : pts) poly.vertices.push_back(p);
    if (poly.vertices.size() >= 2 && poly.vertices.front() == poly.vertices.back()) poly.vertices.pop_back();
    for (const Vec2& p : poly.vertices)
      if (!(std::abs(p.x()) <= Scene::kMaxCoordinate && std::abs(p.y()) <= Scene::kMaxCoordinate))
        r.fail(obstacles[k], key, "coordinates must be within 1e4 m");
    if (const std::string rule = geometry::polygon_rule_violation(poly); !rule.empty()) r.fail(obstacles[k], key, rule);
    Polygon2 q;
    for (const Vec2& p : poly.vertices) q.push_back({p.x(), p.y()});
    s.obstacles.push_back(std::move(q));
  }
  if (const YAML::Node f = root["finger_radius"]) {
    s.finger_radius = r.number(f, "finger_radius");
    if (!(s.finger_radius >= 0.0 && s.finger_radius <= Scene::kMaxFingerRadius))
      r.fail(f, "finger_radius", "must be in [0, 1] m");
  }
  if (const YAML::Node w = root["workspace"]) {
    const Vec2 wh = r.point(w, "workspace");
    if (!(wh.x() > 0 && wh.y() > 0 && wh.x() <= Scene::kMaxCoordinate && wh.y() <= Scene::kMaxCoordinate))
      r.fail(w, "workspace", "[W, H] must be in (0, 1e4] m");
    s.workspace = Workspace{wh.x(), wh.y()};
  }
  if (const auto broken = s.validate(); !broken.empty()) r.fail(obstacles, "obstacles", broken.front());
  return s;
}

}  // namespace pullbounds::config
