#include "active_hpe/sim/world_description.h"

#include <yaml-cpp/yaml.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace active_hpe::sim {
namespace {

constexpr int kFormatVersion = 1;

// Fixed 6 decimals: the text, and so the file, depends only on the values (no shortest round-trip
// formatting that could differ between libraries).
std::string number(double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.6f", value);
  return buffer;
}

template <typename Values>
std::string row(const Values& values) {
  std::string text = "[";
  for (size_t i = 0; i < values.size(); ++i) text += (i ? ", " : "") + number(values[i]);
  return text + "]";
}

std::string row(std::initializer_list<double> values) { return row(std::vector<double>(values)); }

// A key's value read as T, with the file and key in the error.
template <typename T>
T read(const YAML::Node& node, const std::string& key, const std::string& path) {
  if (!node[key]) throw std::runtime_error(path + ": missing key '" + key + "'");
  try {
    return node[key].as<T>();
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(path + ": bad value of '" + key + "': " + e.what());
  }
}

std::vector<std::vector<double>> readRows(const YAML::Node& node, const std::string& key, size_t columns,
                                          const std::string& path) {
  const auto rows = node[key] ? read<std::vector<std::vector<double>>>(node, key, path)
                              : std::vector<std::vector<double>>{};
  for (const auto& r : rows) {
    if (r.size() != columns) {
      throw std::runtime_error(path + ": every entry of '" + key + "' needs " + std::to_string(columns) + " numbers");
    }
  }
  return rows;
}

std::vector<double> readFixedRow(const YAML::Node& node, const std::string& key, size_t columns,
                                 const std::string& path) {
  const auto values = read<std::vector<double>>(node, key, path);
  if (values.size() != columns) {
    throw std::runtime_error(path + ": '" + key + "' needs " + std::to_string(columns) + " numbers");
  }
  return values;
}

}  // namespace

std::string toYaml(const WorldDescription& d) {
  std::ostringstream out;
  out << "# active_hpe world description (src/sim/README.md)\n"
      << "format_version: " << kFormatVersion << "\n"
      << "world: " << d.world << "\n"
      << "seed: " << d.seed << "\n"
      << "frame_id: world\n"
      << "ground: {size_x: " << number(d.ground_size_x) << ", size_y: " << number(d.ground_size_y)
      << ", z: " << number(0.0) << "}\n"
      << "person_start: " << row({d.person_start.x(), d.person_start.y(), d.person_start.z()}) << "\n"
      << "person_path: [" << row({d.person_path_start.x(), d.person_path_start.y()}) << ", "
      << row({d.person_path_end.x(), d.person_path_end.y()}) << "]\n"
      << "path_half_width: " << number(d.path_half_width) << "\n"
      << "clearing_radius: " << number(d.clearing_radius) << "\n"
      << "drone_start: " << row({d.drone_start[0], d.drone_start[1], d.drone_start[2], d.drone_start[3]}) << "\n"
      << "octomap: " << d.octomap_file << "\n"
      << "octomap_resolution: " << number(d.octomap_resolution) << "\n"
      << "trunks:" << (d.trunks.empty() ? " []" : "") << "\n";
  for (const Trunk& t : d.trunks) out << "  - " << row({t.center.x(), t.center.y(), t.radius, t.height}) << "\n";
  out << "canopies:" << (d.canopies.empty() ? " []" : "") << "\n";
  for (const Canopy& c : d.canopies) {
    out << "  - " << row({c.center.x(), c.center.y(), c.center.z(), c.radius}) << "\n";
  }
  return out.str();
}

void writeWorldDescription(const WorldDescription& description, const std::string& path) {
  std::ofstream file(path, std::ios::binary);
  file << toYaml(description);
  if (!file) throw std::runtime_error("cannot write " + path);
}

WorldDescription readWorldDescription(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
  const int version = read<int>(root, "format_version", path);
  if (version != kFormatVersion) {
    throw std::runtime_error(path + ": format_version " + std::to_string(version) + " is not supported");
  }
  WorldDescription d;
  d.world = read<std::string>(root, "world", path);
  d.seed = read<uint32_t>(root, "seed", path);
  const YAML::Node ground = root["ground"];
  if (!ground || !ground.IsMap()) throw std::runtime_error(path + ": 'ground' must be a map");
  d.ground_size_x = read<double>(ground, "size_x", path);
  d.ground_size_y = read<double>(ground, "size_y", path);
  const auto person = readFixedRow(root, "person_start", 3, path);
  d.person_start = Eigen::Vector3d(person[0], person[1], person[2]);
  const auto path_points = readRows(root, "person_path", 2, path);
  if (path_points.size() == 2) {
    d.person_path_start = Eigen::Vector2d(path_points[0][0], path_points[0][1]);
    d.person_path_end = Eigen::Vector2d(path_points[1][0], path_points[1][1]);
  }
  d.path_half_width = root["path_half_width"] ? read<double>(root, "path_half_width", path) : 0.0;
  d.clearing_radius = root["clearing_radius"] ? read<double>(root, "clearing_radius", path) : 0.0;
  const auto drone = readFixedRow(root, "drone_start", 4, path);
  d.drone_start = Eigen::Vector4d(drone[0], drone[1], drone[2], drone[3]);
  d.octomap_file = read<std::string>(root, "octomap", path);
  d.octomap_resolution = read<double>(root, "octomap_resolution", path);
  for (const auto& r : readRows(root, "trunks", 4, path)) d.trunks.push_back({Eigen::Vector2d(r[0], r[1]), r[2], r[3]});
  for (const auto& r : readRows(root, "canopies", 4, path)) d.canopies.push_back({Eigen::Vector3d(r[0], r[1], r[2]), r[3]});
  try {
    d.forest();  // checks every obstacle
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
  return d;
}

}  // namespace active_hpe::sim
