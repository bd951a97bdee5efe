// Reads plain config structs from YAML with errors that name the file and the key.
//
//   auto root = lpvimo::ConfigReader::from_file("configs/lio.yaml");
//   root.get("gravity_mps2", cfg.gravity_mps2);          // optional: keeps the default
//   root.section("imu").require("rate_hz", cfg.rate_hz);  // required
//   root.check_no_unknown_keys();                         // typos are errors, not ignored
//
// Every key read (or looked up with has()) is recorded; unknown_keys() lists the rest.
//
//   root.set("camera.tracker.quality_level=0.9");        // a command-line override (--set)
#pragma once

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

namespace lpvimo {

class ConfigReader {
 public:
  /// Parses a YAML file; throws ConfigError naming the file if it is missing or malformed.
  static ConfigReader from_file(const std::string& path);
  /// Parses YAML text; `source_name` appears in error messages in place of a file name.
  static ConfigReader from_string(const std::string& yaml, const std::string& source_name);

  /// Overrides one value before it is read: `assignment` is "a.b.c=VALUE", the key dotted from
  /// this mapping, VALUE in YAML (a number, true/false, a string, a [list]). Missing sections
  /// are created; a value that is itself a mapping is rejected (set its keys one by one). The
  /// key is checked like any other: a typo is reported by check_no_unknown_keys(). Throws
  /// ConfigError for a malformed assignment or a key whose section is not a mapping.
  void set(const std::string& assignment);

  /// True if the mapping has `key` (marks it as known).
  bool has(const std::string& key) const;
  /// A nested mapping; throws ConfigError if absent or not a mapping.
  ConfigReader section(const std::string& key) const;

  /// Optional values: `out` keeps its default when the key is absent; an ill-typed value throws.
  void get(const std::string& key, double& out) const;
  void get(const std::string& key, int& out) const;
  void get(const std::string& key, bool& out) const;
  void get(const std::string& key, std::string& out) const;
  void get(const std::string& key, std::vector<double>& out) const;
  void get(const std::string& key, Eigen::Vector3d& out) const;
  /// A 4×4 matrix as 16 numbers, row-major (a flat list or four rows of four).
  void get(const std::string& key, Eigen::Matrix4d& out) const;

  /// Required values: throws ConfigError when absent.
  template <typename T>
  void require(const std::string& key, T& out) const {
    if (!has(key)) throw_missing(key);
    get(key, out);
  }

  /// Fully qualified keys of this mapping and its sections that were never read.
  std::vector<std::string> unknown_keys() const;
  /// Throws ConfigError listing every unknown key (the usual last call after loading).
  void check_no_unknown_keys() const;

  /// "file.yaml: key 'a.b'" — the prefix used in error messages.
  std::string where(const std::string& key) const;

  ConfigReader(const ConfigReader&);
  ConfigReader& operator=(const ConfigReader&);
  ~ConfigReader();

  struct Impl;  ///< opaque: keeps yaml-cpp out of the public headers

 private:
  explicit ConfigReader(std::unique_ptr<Impl> impl);
  [[noreturn]] void throw_missing(const std::string& key) const;
  std::unique_ptr<Impl> impl_;
};

}  // namespace lpvimo
