#include "bridge/foxglove.hpp"

#include <cmath>
#include <cstring>
#include <stdexcept>

namespace morphnav::bridge::foxglove {

using nlohmann::json;

namespace {

// --- JSON Schema building blocks (the subset of the official schemas we write) ---
json number() {
  return {{"type", "number"}};
}
json integer() {
  return {{"type", "integer"}};
}
json string() {
  return {{"type", "string"}};
}
json boolean() {
  return {{"type", "boolean"}};
}
json arrayOf(json items) {
  return {{"type", "array"}, {"items", std::move(items)}};
}
json object(const char* title, json properties) {
  json req = json::array();
  for (const auto& [k, v] : properties.items())
    req.push_back(k);
  json o = {{"type", "object"}, {"properties", std::move(properties)}, {"required", req}};
  if (title) o["title"] = title;
  return o;
}
json timeSchema() {
  return object("time", {{"sec", {{"type", "integer"}, {"minimum", 0}}},
                         {"nsec", {{"type", "integer"}, {"minimum", 0}, {"maximum", 999999999}}}});
}
json vec3Schema() {
  return object("foxglove.Vector3", {{"x", number()}, {"y", number()}, {"z", number()}});
}
json quatSchema() {
  return object("foxglove.Quaternion",
                {{"x", number()}, {"y", number()}, {"z", number()}, {"w", number()}});
}
json poseSchema() {
  return object("foxglove.Pose", {{"position", vec3Schema()}, {"orientation", quatSchema()}});
}
json colorSchema() {
  return object("foxglove.Color",
                {{"r", number()}, {"g", number()}, {"b", number()}, {"a", number()}});
}
json fieldsSchema() {
  return arrayOf(object("foxglove.PackedElementField",
                        {{"name", string()}, {"offset", integer()}, {"type", integer()}}));
}
json bytesSchema() {
  return {{"type", "string"}, {"contentEncoding", "base64"}};
}
json anyObjects() {
  return arrayOf({{"type", "object"}});
}

json sceneEntitySchema() {
  return object(
      "foxglove.SceneEntity",
      {{"timestamp", timeSchema()},
       {"frame_id", string()},
       {"id", string()},
       {"lifetime", object("duration", {{"sec", integer()}, {"nsec", integer()}})},
       {"frame_locked", boolean()},
       {"metadata",
        arrayOf(object("foxglove.KeyValuePair", {{"key", string()}, {"value", string()}}))},
       {"arrows", anyObjects()},
       {"cubes", arrayOf(object(
                     "foxglove.CubePrimitive",
                     {{"pose", poseSchema()}, {"size", vec3Schema()}, {"color", colorSchema()}}))},
       {"spheres", arrayOf(object("foxglove.SpherePrimitive", {{"pose", poseSchema()},
                                                               {"size", vec3Schema()},
                                                               {"color", colorSchema()}}))},
       {"cylinders", arrayOf(object("foxglove.CylinderPrimitive", {{"pose", poseSchema()},
                                                                   {"size", vec3Schema()},
                                                                   {"bottom_scale", number()},
                                                                   {"top_scale", number()},
                                                                   {"color", colorSchema()}}))},
       {"lines",
        arrayOf(object(
            "foxglove.LinePrimitive",
            {{"type", integer()},
             {"pose", poseSchema()},
             {"thickness", number()},
             {"scale_invariant", boolean()},
             {"points", arrayOf(object("foxglove.Point3",
                                       {{"x", number()}, {"y", number()}, {"z", number()}}))},
             {"color", colorSchema()},
             {"colors", arrayOf(colorSchema())},
             {"indices", arrayOf(integer())}}))},
       {"triangles", anyObjects()},
       {"texts", arrayOf(object("foxglove.TextPrimitive", {{"pose", poseSchema()},
                                                           {"billboard", boolean()},
                                                           {"font_size", number()},
                                                           {"scale_invariant", boolean()},
                                                           {"color", colorSchema()},
                                                           {"text", string()}}))},
       {"models", anyObjects()}});
}

json schemaJson(std::string_view name) {
  if (name == "foxglove.FrameTransform")
    return object("foxglove.FrameTransform", {{"timestamp", timeSchema()},
                                              {"parent_frame_id", string()},
                                              {"child_frame_id", string()},
                                              {"translation", vec3Schema()},
                                              {"rotation", quatSchema()}});
  if (name == "foxglove.PoseInFrame")
    return object("foxglove.PoseInFrame",
                  {{"timestamp", timeSchema()}, {"frame_id", string()}, {"pose", poseSchema()}});
  if (name == "foxglove.PosesInFrame")
    return object(
        "foxglove.PosesInFrame",
        {{"timestamp", timeSchema()}, {"frame_id", string()}, {"poses", arrayOf(poseSchema())}});
  if (name == "foxglove.Log")
    return object("foxglove.Log", {{"timestamp", timeSchema()},
                                   {"level", integer()},
                                   {"message", string()},
                                   {"name", string()},
                                   {"file", string()},
                                   {"line", integer()}});
  if (name == "foxglove.SceneUpdate")
    return object(
        "foxglove.SceneUpdate",
        {{"deletions",
          arrayOf(object("foxglove.SceneEntityDeletion",
                         {{"timestamp", timeSchema()}, {"type", integer()}, {"id", string()}}))},
         {"entities", arrayOf(sceneEntitySchema())}});
  if (name == "foxglove.PointCloud")
    return object("foxglove.PointCloud", {{"timestamp", timeSchema()},
                                          {"frame_id", string()},
                                          {"pose", poseSchema()},
                                          {"point_stride", integer()},
                                          {"fields", fieldsSchema()},
                                          {"data", bytesSchema()}});
  if (name == "foxglove.Grid")
    return object("foxglove.Grid",
                  {{"timestamp", timeSchema()},
                   {"frame_id", string()},
                   {"pose", poseSchema()},
                   {"column_count", integer()},
                   {"cell_size", object("foxglove.Vector2", {{"x", number()}, {"y", number()}})},
                   {"row_stride", integer()},
                   {"cell_stride", integer()},
                   {"fields", fieldsSchema()},
                   {"data", bytesSchema()}});
  throw std::invalid_argument("no Foxglove schema for '" + std::string(name) + "'");
}

json xyz(const core::Vec3& v) {
  return {{"x", v.x()}, {"y", v.y()}, {"z", v.z()}};
}
json rgba(const Rgba& c) {
  return {{"r", c.r}, {"g", c.g}, {"b", c.b}, {"a", c.a}};
}

}  // namespace

std::string schema(std::string_view name) {
  return schemaJson(name).dump();
}

std::vector<std::string> schemaNames() {
  return {
      "foxglove.FrameTransform", "foxglove.PoseInFrame", "foxglove.PosesInFrame", "foxglove.Log",
      "foxglove.SceneUpdate",    "foxglove.PointCloud",  "foxglove.Grid"};
}

Rgba Rgba::hex(std::string_view rgb, double alpha) {
  if (rgb.size() != 7 || rgb[0] != '#') throw std::invalid_argument("colour must be #rrggbb");
  const auto byte = [&](std::size_t i) {
    return std::stoi(std::string(rgb.substr(i, 2)), nullptr, 16) / 255.0;
  };
  return {byte(1), byte(3), byte(5), alpha};
}

json time(double t_s) {
  const double t = std::max(0.0, t_s);
  auto sec = static_cast<std::int64_t>(std::floor(t));
  auto nsec = static_cast<std::int64_t>(std::llround((t - static_cast<double>(sec)) * 1e9));
  if (nsec >= 1000000000) ++sec, nsec -= 1000000000;
  return {{"sec", sec}, {"nsec", nsec}};
}

json pose(const core::Pose3& p) {
  const auto& q = p.orientation;
  return {{"position", xyz(p.position)},
          {"orientation", {{"x", q.x()}, {"y", q.y()}, {"z", q.z()}, {"w", q.w()}}}};
}

json frameTransform(double t_s, const std::string& parent, const std::string& child,
                    const core::Pose3& p) {
  const json ps = pose(p);
  return {{"timestamp", time(t_s)},
          {"parent_frame_id", parent},
          {"child_frame_id", child},
          {"translation", ps["position"]},
          {"rotation", ps["orientation"]}};
}

json poseInFrame(double t_s, const std::string& frame, const core::Pose3& p) {
  return {{"timestamp", time(t_s)}, {"frame_id", frame}, {"pose", pose(p)}};
}

json posesInFrame(double t_s, const std::string& frame, const std::vector<core::Pose3>& poses) {
  json a = json::array();
  for (const auto& p : poses)
    a.push_back(pose(p));
  return {{"timestamp", time(t_s)}, {"frame_id", frame}, {"poses", std::move(a)}};
}

json log(double t_s, int level, const std::string& name, const std::string& message) {
  return {{"timestamp", time(t_s)}, {"level", level}, {"message", message},
          {"name", name},           {"file", ""},     {"line", 0}};
}

json cube(const core::Vec3& center, const core::Vec3& size, double yaw, const Rgba& c) {
  return {
      {"pose", pose({center, core::quatFromYaw(yaw)})}, {"size", xyz(size)}, {"color", rgba(c)}};
}

json cylinder(const core::Vec3& center, const core::Vec3& size, const Rgba& c) {
  return {{"pose", pose({center, core::Quat::Identity()})},
          {"size", xyz(size)},
          {"bottom_scale", 1.0},
          {"top_scale", 1.0},
          {"color", rgba(c)}};
}

json sphere(const core::Vec3& center, double d, const Rgba& c) {
  return {{"pose", pose({center, core::Quat::Identity()})},
          {"size", xyz(core::Vec3::Constant(d))},
          {"color", rgba(c)}};
}

json line(const std::vector<core::Vec3>& points, const Rgba& c, double thickness, int type) {
  json pts = json::array();
  for (const auto& p : points)
    pts.push_back(xyz(p));
  return {{"type", type},
          {"pose", pose({})},
          {"thickness", thickness},
          {"scale_invariant", false},
          {"points", std::move(pts)},
          {"color", rgba(c)},
          {"colors", json::array()},
          {"indices", json::array()}};
}

json text(const core::Vec3& at, const std::string& s, const Rgba& c, double size_px) {
  return {{"pose", pose({at, core::Quat::Identity()})},
          {"billboard", true},
          {"font_size", size_px},
          {"scale_invariant", true},
          {"color", rgba(c)},
          {"text", s}};
}

json entity(double t_s, const std::string& frame, const std::string& id) {
  const json none = json::array();
  return {{"timestamp", time(t_s)},
          {"frame_id", frame},
          {"id", id},
          {"lifetime", {{"sec", 0}, {"nsec", 0}}},  // 0: until replaced or deleted
          {"frame_locked", false},
          {"metadata", none},
          {"arrows", none},
          {"cubes", none},
          {"spheres", none},
          {"cylinders", none},
          {"lines", none},
          {"triangles", none},
          {"texts", none},
          {"models", none}};
}

json sceneUpdate(double t_s, std::vector<json> entities, bool replace_all) {
  json del = json::array();
  if (replace_all) del.push_back({{"timestamp", time(t_s)}, {"type", 1}, {"id", ""}});
  return {{"deletions", std::move(del)}, {"entities", std::move(entities)}};
}

std::string base64(const void* data, std::size_t size) {
  static constexpr char kTable[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  const auto* p = static_cast<const unsigned char*>(data);
  std::string out;
  out.reserve((size + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < size; i += 3) {
    const unsigned v = (p[i] << 16) | (p[i + 1] << 8) | p[i + 2];
    out += kTable[(v >> 18) & 63];
    out += kTable[(v >> 12) & 63];
    out += kTable[(v >> 6) & 63];
    out += kTable[v & 63];
  }
  if (i < size) {
    const unsigned v = (p[i] << 16) | (i + 1 < size ? p[i + 1] << 8 : 0);
    out += kTable[(v >> 18) & 63];
    out += kTable[(v >> 12) & 63];
    out += i + 1 < size ? kTable[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

json pointCloud(double t_s, const std::string& frame, const std::vector<Eigen::Vector3f>& points) {
  std::vector<float> flat;
  flat.reserve(points.size() * 3);
  for (const auto& p : points)
    flat.insert(flat.end(), {p.x(), p.y(), p.z()});
  constexpr int kFloat32 = 7;  // foxglove.NumericType.FLOAT32
  return {{"timestamp", time(t_s)},
          {"frame_id", frame},
          {"pose", pose({})},
          {"point_stride", 12},
          {"fields",
           {{{"name", "x"}, {"offset", 0}, {"type", kFloat32}},
            {{"name", "y"}, {"offset", 4}, {"type", kFloat32}},
            {{"name", "z"}, {"offset", 8}, {"type", kFloat32}}}},
          {"data", base64(flat.data(), flat.size() * sizeof(float))}};
}

json grid(double t_s, const std::string& frame, const core::Vec3& origin, double cell_size,
          std::uint32_t columns, const std::vector<std::uint8_t>& cells, const std::string& name) {
  constexpr int kUint8 = 1;  // foxglove.NumericType.UINT8
  return {{"timestamp", time(t_s)},
          {"frame_id", frame},
          {"pose", pose({origin, core::Quat::Identity()})},
          {"column_count", columns},
          {"cell_size", {{"x", cell_size}, {"y", cell_size}}},
          {"row_stride", columns},
          {"cell_stride", 1},
          {"fields", {{{"name", name}, {"offset", 0}, {"type", kUint8}}}},
          {"data", base64(cells.data(), cells.size())}};
}

}  // namespace morphnav::bridge::foxglove
