#include "yaml_fields.hpp"

#include <cmath>
#include <sstream>
#include <string>

namespace cinemesh::detail {
namespace {

// A value as an error message shows it: whole up to a line's worth, else its start and its length.
std::string shown_value(const std::string& value) {
  constexpr std::size_t kShown = 60;
  if (value.size() <= kShown) return "'" + value + "'";
  return "'" + value.substr(0, kShown) + "...' (" + std::to_string(value.size()) + " characters)";
}

std::string describe(const YAML::Node& node) {
  if (node.IsScalar()) return shown_value(node.Scalar());
  if (node.IsSequence()) return "a list";
  if (node.IsMap()) return "a mapping";
  return "nothing";
}

std::string bounds_text(double lo, double hi) {
  std::ostringstream out;
  out << "[" << lo << ", " << hi << "]";
  return out.str();
}

}  // namespace

YamlFields::YamlFields(const YAML::Node& node, std::string key_path, std::shared_ptr<const std::string> file)
    : node_(node), key_path_(std::move(key_path)), file_(std::move(file)) {
  if (node_ && !node_.IsNull() && !node_.IsMap()) {
    fail_at(node_, "", "expected a mapping of keys, got " + describe(node_));
  }
}

bool YamlFields::has(const std::string& key) const { return node_ && node_.IsMap() && node_[key]; }

std::optional<YAML::Node> YamlFields::lookup(const std::string& key) {
  read_.insert(key);
  if (!has(key)) return std::nullopt;
  YAML::Node value = node_[key];
  if (value.IsNull()) return std::nullopt;
  return value;
}

std::string YamlFields::full_key(const std::string& key) const {
  if (key.empty()) return key_path_;
  if (key_path_.empty()) return key;
  return key_path_ + "." + key;
}

void YamlFields::fail(const std::string& key, const std::string& reason) const {
  if (has(key)) fail_at(node_[key], key, reason);
  fail_at(node_, key, reason);
}

void YamlFields::fail_at(const YAML::Node& node, const std::string& key, const std::string& reason) const {
  int line = -1;
  int column = -1;
  if (node) {
    const YAML::Mark mark = node.Mark();
    if (mark.line >= 0) {
      line = mark.line + 1;
      column = mark.column + 1;
    }
  }
  throw ScenarioError(*file_, full_key(key).empty() ? "(top level)" : full_key(key), reason, line, column);
}

double YamlFields::scalar_number(const YAML::Node& node, const std::string& key) const {
  double value = 0.0;
  if (!node.IsScalar() || !YAML::convert<double>::decode(node, value)) {
    fail_at(node, key, "expected a number, got " + describe(node));
  }
  if (!std::isfinite(value)) fail_at(node, key, "expected a finite number, got " + describe(node));
  return value;
}

double YamlFields::number(const std::string& key, double fallback, double lo, double hi) {
  const auto node = lookup(key);
  if (!node) return fallback;
  const double value = scalar_number(*node, key);
  if (value < lo || value > hi) {
    fail_at(*node, key, "expected a number in " + bounds_text(lo, hi) + ", got " + describe(*node));
  }
  return value;
}

double YamlFields::required_number(const std::string& key, double lo, double hi) {
  if (!lookup(key)) fail(key, "required key is missing (a number in " + bounds_text(lo, hi) + ")");
  return number(key, 0.0, lo, hi);
}

int YamlFields::integer(const std::string& key, int fallback, int lo, int hi) {
  const auto node = lookup(key);
  if (!node) return fallback;
  long long value = 0;
  if (!node->IsScalar() || !YAML::convert<long long>::decode(*node, value)) {
    fail_at(*node, key, "expected an integer, got " + describe(*node));
  }
  if (value < lo || value > hi) {
    fail_at(*node, key, "expected an integer in " + bounds_text(lo, hi) + ", got " + describe(*node));
  }
  return static_cast<int>(value);
}

bool YamlFields::boolean(const std::string& key, bool fallback) {
  const auto node = lookup(key);
  if (!node) return fallback;
  bool value = false;
  if (!node->IsScalar() || !YAML::convert<bool>::decode(*node, value)) {
    fail_at(*node, key, "expected true or false, got " + describe(*node));
  }
  return value;
}

std::string YamlFields::text(const std::string& key, const std::string& fallback) {
  const auto node = lookup(key);
  if (!node) return fallback;
  if (!node->IsScalar()) fail_at(*node, key, "expected text, got " + describe(*node));
  return node->Scalar();
}

std::string YamlFields::choice(const std::string& key, const std::string& fallback,
                               std::initializer_list<const char*> allowed) {
  std::string value = text(key, fallback);
  std::string options;
  for (const char* option : allowed) {
    if (value == option) return value;
    options += options.empty() ? option : std::string(", ") + option;
  }
  fail(key, "expected one of " + options + ", got " + shown_value(value));
}

std::string YamlFields::required_choice(const std::string& key, std::initializer_list<const char*> allowed) {
  if (!lookup(key)) {
    std::string options;
    for (const char* option : allowed) options += options.empty() ? option : std::string(", ") + option;
    fail(key, "required key is missing (one of " + options + ")");
  }
  return choice(key, "", allowed);
}

double YamlFields::degrees(const std::string& key, double fallback_radians, double lo_deg, double hi_deg) {
  return deg_to_rad(number(key, rad_to_deg(fallback_radians), lo_deg, hi_deg));
}

std::vector<double> YamlFields::number_list(const std::string& key, std::size_t size) {
  const auto node = lookup(key);
  if (!node) fail(key, "required key is missing (a list of " + std::to_string(size) + " numbers)");
  if (!node->IsSequence() || node->size() != size) {
    fail_at(*node, key, "expected a list of " + std::to_string(size) + " numbers, got " + describe(*node) +
                            (node->IsSequence() ? " of " + std::to_string(node->size()) : ""));
  }
  std::vector<double> values;
  for (std::size_t i = 0; i < size; ++i) values.push_back(scalar_number((*node)[i], key));
  return values;
}

Vec2 YamlFields::vec2(const std::string& key) {
  const auto v = number_list(key, 2);
  return {v[0], v[1]};
}

Vec3 YamlFields::vec3(const std::string& key) {
  const auto v = number_list(key, 3);
  return {v[0], v[1], v[2]};
}

std::pair<double, double> YamlFields::range(const std::string& key, std::pair<double, double> fallback,
                                            double min, double max) {
  if (!lookup(key)) return fallback;
  const auto v = number_list(key, 2);
  if (v[0] < min || v[1] > max || !(v[0] < v[1])) {
    fail(key, "expected [low, high] within " + bounds_text(min, max) + " with low < high, got " +
                  bounds_text(v[0], v[1]));
  }
  return {v[0], v[1]};
}

YamlFields YamlFields::mapping(const std::string& key) {
  const auto node = lookup(key);
  return YamlFields(node ? *node : YAML::Node(), full_key(key), file_);
}

std::vector<YamlFields> YamlFields::list_of_mappings(const std::string& key) {
  std::vector<YamlFields> items;
  const auto node = lookup(key);
  if (!node) return items;
  if (!node->IsSequence()) fail_at(*node, key, "expected a list, got " + describe(*node));
  for (std::size_t i = 0; i < node->size(); ++i) {
    items.emplace_back((*node)[i], full_key(key) + "[" + std::to_string(i) + "]", file_);
  }
  return items;
}

std::vector<Vec3> YamlFields::list_of_vec3(const std::string& key) {
  std::vector<Vec3> points;
  const auto node = lookup(key);
  if (!node) return points;
  if (!node->IsSequence()) fail_at(*node, key, "expected a list of [x, y, z] points, got " + describe(*node));
  for (std::size_t i = 0; i < node->size(); ++i) {
    const YAML::Node item = (*node)[i];
    const std::string item_key = key + "[" + std::to_string(i) + "]";
    if (!item.IsSequence() || item.size() != 3) {
      fail_at(item, item_key, "expected a point [x, y, z], got " + describe(item));
    }
    points.emplace_back(scalar_number(item[0], item_key), scalar_number(item[1], item_key),
                        scalar_number(item[2], item_key));
  }
  return points;
}

void YamlFields::reject_unknown_keys() const {
  if (!node_ || !node_.IsMap()) return;
  for (const auto& entry : node_) {
    // A flow mapping like {base: [1, 2],[3, 4]} makes a list a key: no name at all.
    if (!entry.first.IsScalar()) fail_at(entry.first, "", "expected a key name, got " + describe(entry.first));
    const std::string key = entry.first.as<std::string>();
    if (!read_.contains(key)) {
      std::string known;
      for (const auto& k : read_) known += known.empty() ? k : ", " + k;
      fail_at(entry.first, key, "unknown key (known here: " + known + ")");
    }
  }
}

}  // namespace cinemesh::detail
