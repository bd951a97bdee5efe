#include "lpvimo/io/config_reader.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <memory>
#include <set>
#include <sstream>

#include "lpvimo/core/error.hpp"

namespace lpvimo {

// The YAML tree is shared by a reader and the sections taken from it, and so is the set of keys
// that were read, so that unknown_keys() on the root sees reads made through any section.
struct ConfigReader::Impl {
  std::shared_ptr<std::set<std::string>> used;
  std::string source;  // file name or caller-given name
  std::string prefix;  // "a.b." for nested sections, "" at the root
  YAML::Node node;
  std::shared_ptr<std::set<std::string>> overridden;  // fully qualified keys given by set()
};

ConfigReader::ConfigReader(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
ConfigReader::ConfigReader(const ConfigReader& o) : impl_(std::make_unique<Impl>(*o.impl_)) {}
ConfigReader& ConfigReader::operator=(const ConfigReader& o) {
  impl_ = std::make_unique<Impl>(*o.impl_);
  return *this;
}
ConfigReader::~ConfigReader() = default;

namespace {
// yaml-cpp keeps a repeated key in the map and node[key] returns its first copy, so a block
// appended to a preset to override it would be ignored without a word: refuse it.
void check_no_duplicate_keys(const YAML::Node& node, const std::string& prefix,
                             const std::string& source) {
  if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i) {
      check_no_duplicate_keys(node[i], prefix + std::to_string(i) + ".", source);
    }
    return;
  }
  if (!node.IsMap()) return;
  std::set<std::string> seen;
  for (const auto& kv : node) {
    const std::string key = prefix + kv.first.Scalar();
    if (!seen.insert(kv.first.Scalar()).second) {
      throw ConfigError(source + ": duplicate key '" + key + "' (line " +
                        std::to_string(kv.first.Mark().line + 1) +
                        "): each key may appear once per section");
    }
    check_no_duplicate_keys(kv.second, key + ".", source);
  }
}

std::unique_ptr<ConfigReader::Impl> make_root(YAML::Node node, const std::string& source) {
  auto impl = std::make_unique<ConfigReader::Impl>();
  impl->used = std::make_shared<std::set<std::string>>();
  impl->overridden = std::make_shared<std::set<std::string>>();
  impl->source = source;
  if (node.IsNull()) node.reset(YAML::Node(YAML::NodeType::Map));  // empty file = empty map
  if (!node.IsMap()) throw ConfigError(source + ": the top level must be a mapping of keys");
  check_no_duplicate_keys(node, "", source);
  impl->node.reset(node);  // rebind; operator= on a YAML::Node would write into the tree
  return impl;
}
}  // namespace

ConfigReader ConfigReader::from_file(const std::string& path) {
  YAML::Node node;
  try {
    node.reset(YAML::LoadFile(path));
  } catch (const YAML::BadFile&) {
    throw ConfigError(path + ": cannot open config file");
  } catch (const YAML::Exception& e) {
    throw ConfigError(path + ": YAML syntax error: " + e.what());
  }
  return ConfigReader(make_root(node, path));
}

ConfigReader ConfigReader::from_string(const std::string& yaml, const std::string& source_name) {
  YAML::Node node;
  try {
    node.reset(YAML::Load(yaml));
  } catch (const YAML::Exception& e) {
    throw ConfigError(source_name + ": YAML syntax error: " + e.what());
  }
  return ConfigReader(make_root(node, source_name));
}

std::string ConfigReader::where(const std::string& key) const {
  const std::string full = impl_->prefix + key;
  return impl_->source + ": key '" + full + "'" +
         (impl_->overridden->count(full) ? " (given by an override)" : "");
}

void ConfigReader::set(const std::string& assignment) {
  const std::size_t eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == assignment.size()) {
    throw ConfigError("override '" + assignment + "' must be KEY=VALUE, e.g. window.size=15");
  }
  const std::string dotted = assignment.substr(0, eq);
  const std::string text = assignment.substr(eq + 1);
  std::vector<std::string> parts;
  for (std::size_t begin = 0;;) {
    const std::size_t dot = dotted.find('.', begin);
    parts.push_back(dotted.substr(begin, dot - begin));
    if (parts.back().empty()) throw ConfigError("override '" + assignment + "': empty key part");
    if (dot == std::string::npos) break;
    begin = dot + 1;
  }
  YAML::Node value;
  try {
    value.reset(YAML::Load(text));
  } catch (const YAML::Exception& e) {
    throw ConfigError("override '" + assignment + "': the value is not YAML: " + e.what());
  }
  if (value.IsMap()) {
    throw ConfigError("override '" + assignment +
                      "': the value is a mapping; set its keys one "
                      "by one (a.b.c=VALUE)");
  }
  // Walk down with reset(), never operator=, which would write one node into another.
  YAML::Node node;
  node.reset(impl_->node);
  std::string walked = impl_->prefix;
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    walked += parts[i];
    if (!node[parts[i]]) node[parts[i]] = YAML::Node(YAML::NodeType::Map);
    YAML::Node child = node[parts[i]];
    if (!child.IsMap()) {
      throw ConfigError("override '" + assignment + "': " + impl_->source + " has '" + walked +
                        "' as a value, not a section");
    }
    node.reset(child);
    walked += ".";
  }
  node[parts.back()] = value;
  impl_->overridden->insert(walked + parts.back());
}

void ConfigReader::throw_missing(const std::string& key) const {
  throw ConfigError(where(key) + " is required but missing");
}

bool ConfigReader::has(const std::string& key) const {
  impl_->used->insert(impl_->prefix + key);
  return static_cast<bool>(impl_->node[key]);
}

ConfigReader ConfigReader::section(const std::string& key) const {
  if (!has(key)) throw_missing(key);
  const YAML::Node child = impl_->node[key];
  if (!child.IsMap()) throw ConfigError(where(key) + " must be a mapping of keys");
  auto impl = std::make_unique<Impl>(*impl_);
  impl->prefix = impl_->prefix + key + ".";
  impl->node.reset(child);
  return ConfigReader(std::move(impl));
}

namespace {
template <typename T>
T convert(const YAML::Node& n, const std::string& where, const char* type_name) {
  if (!n.IsScalar()) throw ConfigError(where + " must be " + type_name);
  try {
    return n.as<T>();
  } catch (const YAML::Exception&) {
    throw ConfigError(where + " must be " + type_name + ", got '" + n.Scalar() + "'");
  }
}

std::vector<double> flatten_numbers(const YAML::Node& n, const std::string& where) {
  std::vector<double> out;
  if (!n.IsSequence()) throw ConfigError(where + " must be a list of numbers");
  for (const auto& item : n) {
    if (item.IsSequence()) {
      for (const auto& x : item) out.push_back(convert<double>(x, where, "a list of numbers"));
    } else {
      out.push_back(convert<double>(item, where, "a list of numbers"));
    }
  }
  for (double x : out) {
    if (!std::isfinite(x)) throw ConfigError(where + " contains a non-finite number");
  }
  return out;
}
}  // namespace

void ConfigReader::get(const std::string& key, double& out) const {
  if (!has(key)) return;
  const double v = convert<double>(impl_->node[key], where(key), "a number");
  if (!std::isfinite(v)) throw ConfigError(where(key) + " must be finite");
  out = v;
}

void ConfigReader::get(const std::string& key, int& out) const {
  if (!has(key)) return;
  // yaml-cpp reads "010" as octal 8 and "0x14" as 20; a config means decimal.
  const YAML::Node& n = impl_->node[key];
  const std::string& text = n.IsScalar() ? n.Scalar() : std::string();
  const std::size_t i = (!text.empty() && (text[0] == '+' || text[0] == '-')) ? 1 : 0;
  const bool decimal = i < text.size() && (text[i] != '0' || i + 1 == text.size()) &&
                       text.find_first_not_of("0123456789", i) == std::string::npos;
  const int v = convert<int>(n, where(key), "an integer");
  if (!decimal) {
    throw ConfigError(where(key) + " must be a decimal integer (no leading zeros), got '" + text +
                      "'");
  }
  out = v;
}

void ConfigReader::get(const std::string& key, bool& out) const {
  if (!has(key)) return;
  out = convert<bool>(impl_->node[key], where(key), "true or false");
}

void ConfigReader::get(const std::string& key, std::string& out) const {
  if (!has(key)) return;
  out = convert<std::string>(impl_->node[key], where(key), "a string");
}

void ConfigReader::get(const std::string& key, std::vector<double>& out) const {
  if (!has(key)) return;
  out = flatten_numbers(impl_->node[key], where(key));
}

void ConfigReader::get(const std::string& key, Eigen::Vector3d& out) const {
  if (!has(key)) return;
  const std::vector<double> v = flatten_numbers(impl_->node[key], where(key));
  if (v.size() != 3) {
    throw ConfigError(where(key) + " must have 3 numbers, got " + std::to_string(v.size()));
  }
  out = Eigen::Vector3d(v[0], v[1], v[2]);
}

void ConfigReader::get(const std::string& key, Eigen::Matrix4d& out) const {
  if (!has(key)) return;
  const std::vector<double> v = flatten_numbers(impl_->node[key], where(key));
  if (v.size() != 16) {
    throw ConfigError(where(key) + " must have 16 numbers (4×4 row-major), got " +
                      std::to_string(v.size()));
  }
  out = Eigen::Map<const Eigen::Matrix<double, 4, 4, Eigen::RowMajor>>(v.data());
}

std::vector<std::string> ConfigReader::unknown_keys() const {
  std::vector<std::string> unknown;
  // Depth-first walk over mappings; a key counts as known if it, or any key below it, was read.
  struct Walker {
    const std::set<std::string>& used;
    std::vector<std::string>& unknown;
    void walk(const YAML::Node& node, const std::string& prefix) {
      for (const auto& kv : node) {
        const std::string key = prefix + kv.first.as<std::string>();
        if (!used.count(key)) {
          unknown.push_back(key);
        } else if (kv.second.IsMap()) {
          walk(kv.second, key + ".");
        }
      }
    }
  };
  Walker{*impl_->used, unknown}.walk(impl_->node, impl_->prefix);
  return unknown;
}

void ConfigReader::check_no_unknown_keys() const {
  const std::vector<std::string> unknown = unknown_keys();
  if (unknown.empty()) return;
  std::ostringstream msg;
  msg << impl_->source << ": unknown key" << (unknown.size() > 1 ? "s" : "") << ":";
  for (const auto& k : unknown) msg << " '" << k << "'";
  throw ConfigError(msg.str());
}

}  // namespace lpvimo
