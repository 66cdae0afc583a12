#pragma once
// Foxglove message builders, JSON encoding (https://docs.foxglove.dev/docs/visualization/
// message-schemas): what Foxglove's 3D, plot, map and log panels read from an MCAP file with
// message encoding "json" and schema encoding "jsonschema". Bytes fields (point cloud, grid)
// are base64 strings, as the JSON encoding requires. The test suite validates every message we
// log against the official schemas (npm @foxglove/schemas) with a JSON Schema validator.

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "core/geometry.hpp"

namespace morphnav::bridge::foxglove {

/// The JSON Schema text we register for `name` ("foxglove.PoseInFrame", ...): the fields we
/// write, with their types. Throws std::invalid_argument for a name we do not write.
std::string schema(std::string_view name);
/// Every schema name schema() knows.
std::vector<std::string> schemaNames();

struct Rgba {
  double r = 0, g = 0, b = 0, a = 1;
  /// "#1f77b4" (alpha 1).
  static Rgba hex(std::string_view rgb, double alpha = 1.0);
};

nlohmann::json time(double t_s);
nlohmann::json pose(const core::Pose3& p);
nlohmann::json frameTransform(double t_s, const std::string& parent, const std::string& child,
                              const core::Pose3& child_in_parent);
nlohmann::json poseInFrame(double t_s, const std::string& frame, const core::Pose3& p);
nlohmann::json posesInFrame(double t_s, const std::string& frame,
                            const std::vector<core::Pose3>& poses);
/// level: 1 debug, 2 info, 3 warning, 4 error, 5 fatal.
nlohmann::json log(double t_s, int level, const std::string& name, const std::string& message);

// Scene primitives (foxglove.SceneUpdate).
nlohmann::json cube(const core::Vec3& center, const core::Vec3& size, double yaw, const Rgba& c);
/// Upright cylinder; `size` = (diameter, diameter, height).
nlohmann::json cylinder(const core::Vec3& center, const core::Vec3& size, const Rgba& c);
nlohmann::json sphere(const core::Vec3& center, double diameter, const Rgba& c);
/// type: 0 line strip, 2 line list. thickness in metres.
nlohmann::json line(const std::vector<core::Vec3>& points, const Rgba& c, double thickness,
                    int type = 0);
nlohmann::json text(const core::Vec3& at, const std::string& s, const Rgba& c, double size_px);
/// One entity; fill `cubes`, `spheres`, `lines`, `texts` of the returned object.
nlohmann::json entity(double t_s, const std::string& frame, const std::string& id);
/// {deletions: [], entities: [...]}; `replace_all`: a deletion of every earlier entity first.
nlohmann::json sceneUpdate(double t_s, std::vector<nlohmann::json> entities, bool replace_all);

/// foxglove.PointCloud of float32 x, y, z.
nlohmann::json pointCloud(double t_s, const std::string& frame,
                          const std::vector<Eigen::Vector3f>& points);
/// foxglove.Grid of one uint8 field `name`, row-major from the corner at `origin` (x columns).
nlohmann::json grid(double t_s, const std::string& frame, const core::Vec3& origin,
                    double cell_size, std::uint32_t columns, const std::vector<std::uint8_t>& cells,
                    const std::string& name);

std::string base64(const void* data, std::size_t size);

}  // namespace morphnav::bridge::foxglove
