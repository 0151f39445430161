#pragma once
// Reads a YAML config with errors that name the file and the dotted key.
#include <yaml-cpp/yaml.h>

#include <memory>
#include <string>
#include <vector>

#include "hil/util/config_error.h"

namespace hil {

class YamlReader {
 public:
  // Loads a file; throws ConfigError if it is missing or does not parse. A top-level
  // `based_on: FILE` (or a list of files, merged in order) takes another file, found as a
  // path is (below): its mappings are merged key by key, this file's values win, and lists
  // and scalars are replaced whole. Errors then name this file.
  static YamlReader load(const std::string& path);
  // Where a relative path in a config is looked for, after the folders of the file that
  // names it and of its based_on files: each folder of $HIL_ARM_CONFIG_PATH (':'
  // separated), then the data folder's configs/ (so `robots/dobdpf_5dof.urdf` or
  // `controller/dobdpf_conventional.yaml` work from anywhere), as ROS's package:// or
  // MuJoCo's include path.
  static std::vector<std::string> searchPath();
  // `relative` in `folders` then the search path: the first that exists. Throws
  // ConfigError (`file`, `key`) naming every place it tried.
  static std::string find(const std::string& relative, const std::vector<std::string>& folders,
                          const std::string& file, const std::string& key);
  // What a recording stores so that a replay needs nothing else: the file's text, or
  // with `based_on` the merged document.
  static std::string selfContainedText(const std::string& path);
  YamlReader(YAML::Node node, std::string file, std::string key,
             std::shared_ptr<const std::vector<std::string>> folders = nullptr);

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
  // A path: absolute as it is, relative ones found in this file's folder, its based_on
  // files' folders, then searchPath(); throws ConfigError naming what it tried.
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
  // The folders a relative path is looked for in first: this file's, then its bases'.
  std::shared_ptr<const std::vector<std::string>> folders_;
};

}  // namespace hil
