#pragma once
// Reads a YAML config with errors that name the file and the dotted key.
#include <yaml-cpp/yaml.h>

#include <string>
#include <vector>

#include "hil/util/config_error.h"

namespace hil {

class YamlReader {
 public:
  // Loads a file; throws ConfigError if it is missing or does not parse. A top-level
  // `based_on: FILE` (or a list of files, merged in order) takes that file from the same
  // folder as the start: its mappings are merged key by key, this file's values win, and
  // lists and scalars are replaced whole. Errors then name this file.
  static YamlReader load(const std::string& path);
  // What a recording stores so that a replay needs nothing else: the file's text, or
  // with `based_on` the merged document.
  static std::string selfContainedText(const std::string& path);
  YamlReader(YAML::Node node, std::string file, std::string key);

  bool has(const std::string& key) const;
  YamlReader child(const std::string& key) const;              // required mapping
  std::vector<YamlReader> list(const std::string& key) const;  // required sequence

  // Numbers are checked finite and within [lo, hi].
  double number(const std::string& key, double lo, double hi) const;
  double number(const std::string& key, double lo, double hi, double fallback) const;
  int64_t integer(const std::string& key, int64_t lo, int64_t hi) const;
  int64_t integer(const std::string& key, int64_t lo, int64_t hi, int64_t fallback) const;
  bool boolean(const std::string& key, bool fallback) const;
  std::string text(const std::string& key) const;
  std::string text(const std::string& key, const std::string& fallback) const;
  // A fixed-length list of numbers, each within [lo, hi].
  std::vector<double> numbers(const std::string& key, size_t count, double lo, double hi) const;
  // A path relative to this file's folder becomes absolute.
  std::string path(const std::string& key) const;

  [[noreturn]] void fail(const std::string& key, const std::string& what) const;
  const std::string& file() const { return file_; }
  std::string keyPath(const std::string& key) const;
  const YAML::Node& node() const { return node_; }
  // Every key present in this mapping must be one of `known`: a typo is an error, not a
  // silently ignored setting.
  void onlyKeys(const std::vector<std::string>& known) const;

 private:
  YAML::Node get(const std::string& key) const;
  YAML::Node node_;
  std::string file_;
  std::string key_;
};

}  // namespace hil
