#pragma once
// Validated reading of YAML mappings: every error names the file, the full key and
// the reason, and keys nobody read are reported as unknown (typos fail loudly).

#include "cinemesh/common/geometry.hpp"
#include "cinemesh/common/scenario.hpp"

#include <yaml-cpp/yaml.h>

#include <initializer_list>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace cinemesh::detail {

class YamlFields {
 public:
  /// Wraps @p node, which must be a mapping (or absent: then every key is absent).
  YamlFields(const YAML::Node& node, std::string key_path, std::shared_ptr<const std::string> file);

  bool has(const std::string& key) const;

  double number(const std::string& key, double fallback, double lo, double hi);
  double required_number(const std::string& key, double lo, double hi);
  int integer(const std::string& key, int fallback, int lo, int hi);
  bool boolean(const std::string& key, bool fallback);
  std::string text(const std::string& key, const std::string& fallback);
  std::string choice(const std::string& key, const std::string& fallback,
                     std::initializer_list<const char*> allowed);
  std::string required_choice(const std::string& key, std::initializer_list<const char*> allowed);
  /// A value given in degrees under @p key, returned in radians.
  double degrees(const std::string& key, double fallback_radians, double lo_deg, double hi_deg);
  Vec2 vec2(const std::string& key);
  Vec3 vec3(const std::string& key);
  /// A 2-element [lo, hi] list with lo < hi, each within [min, max].
  std::pair<double, double> range(const std::string& key, std::pair<double, double> fallback,
                                  double min, double max);
  /// A nested mapping (absent: an empty one).
  YamlFields mapping(const std::string& key);
  /// A sequence of mappings; each item is read with its index in the key path.
  std::vector<YamlFields> list_of_mappings(const std::string& key);
  /// A sequence of points.
  std::vector<Vec3> list_of_vec3(const std::string& key);

  /// Reports the first key that was never read.
  void reject_unknown_keys() const;

  /// Throws ScenarioError for @p key (relative to this mapping) with the key's position.
  [[noreturn]] void fail(const std::string& key, const std::string& reason) const;

  const std::string& key_path() const { return key_path_; }

 private:
  std::optional<YAML::Node> lookup(const std::string& key);
  std::string full_key(const std::string& key) const;
  double scalar_number(const YAML::Node& node, const std::string& key) const;
  std::vector<double> number_list(const std::string& key, std::size_t size);
  [[noreturn]] void fail_at(const YAML::Node& node, const std::string& key, const std::string& reason) const;

  YAML::Node node_;
  std::string key_path_;
  std::shared_ptr<const std::string> file_;
  std::set<std::string> read_;
};

}  // namespace cinemesh::detail
