#include "hil/util/yaml_reader.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "hil/util/data_dir.h"

namespace hil {

namespace {

YAML::Node parse(const std::string& path) {
  if (!std::filesystem::exists(path)) throw ConfigError(path, "", "file not found");
  try {
    return YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw ConfigError(path, "", std::string("not valid YAML: ") + e.what());
  }
}

// `over` onto `base`: mappings key by key, anything else replaced.
YAML::Node merged(const YAML::Node& base, const YAML::Node& over) {
  if (!base.IsMap() || !over.IsMap()) return YAML::Clone(over);
  YAML::Node out = YAML::Clone(base);
  for (const auto& kv : over) {
    const std::string key = kv.first.as<std::string>();
    out[key] = out[key].IsDefined() ? merged(out[key], kv.second) : YAML::Clone(kv.second);
  }
  return out;
}

YAML::Node resolved(const std::string& path, int depth, std::vector<std::string>& folders) {
  YAML::Node doc = parse(path);
  folders.push_back(std::filesystem::path(path).parent_path().lexically_normal().string());
  if (!doc.IsMap() || !doc["based_on"].IsDefined()) return doc;
  if (depth > 8) throw ConfigError(path, "based_on", "more than 8 levels (a cycle?)");
  const YAML::Node bases = doc["based_on"];
  if (!bases.IsScalar() && !bases.IsSequence())
    throw ConfigError(path, "based_on", "expected a file name or a list of them");
  const std::vector<std::string> own{folders.back()};
  YAML::Node out(YAML::NodeType::Map);
  auto take = [&](const YAML::Node& name) {
    // Found as any path is: beside this file first, then along the search path; the
    // base's own relative paths are then looked for beside the base too.
    const std::string base = YamlReader::find(name.as<std::string>(), own, path, "based_on");
    out = merged(out, resolved(base, depth + 1, folders));
  };
  if (bases.IsScalar()) take(bases);
  for (const auto& b : bases) take(b);
  doc.remove("based_on");
  return merged(out, doc);
}

YAML::Node resolved(const std::string& path, int depth) {
  std::vector<std::string> folders;
  return resolved(path, depth, folders);
}

}  // namespace

YamlReader YamlReader::load(const std::string& path) {
  auto folders = std::make_shared<std::vector<std::string>>();
  YAML::Node doc = resolved(path, 0, *folders);
  return YamlReader(std::move(doc), path, "", std::move(folders));
}

std::vector<std::string> YamlReader::searchPath() {
  std::vector<std::string> dirs;
  if (const char* env = std::getenv("HIL_ARM_CONFIG_PATH"); env != nullptr) {
    std::stringstream list(env);
    for (std::string dir; std::getline(list, dir, ':');) {
      if (!dir.empty()) dirs.push_back(dir);
    }
  }
  try {
    dirs.push_back(dataDir() + "/configs");
  } catch (const std::exception&) {  // no data folder: explicit paths only
  }
  return dirs;
}

std::string YamlReader::find(const std::string& relative, const std::vector<std::string>& folders,
                             const std::string& file, const std::string& key) {
  const std::filesystem::path p(relative);
  if (p.is_absolute()) return p.lexically_normal().string();
  std::vector<std::string> tried;
  std::vector<std::string> dirs = folders;
  for (const std::string& d : searchPath()) dirs.push_back(d);
  for (const std::string& d : dirs) {
    const std::string candidate = (std::filesystem::path(d) / p).lexically_normal().string();
    if (std::filesystem::exists(candidate)) return candidate;
    if (std::find(tried.begin(), tried.end(), candidate) == tried.end()) tried.push_back(candidate);
  }
  std::string where;
  for (const std::string& t : tried) where += (where.empty() ? "" : ", ") + t;
  throw ConfigError(file, key,
                    "'" + relative + "' not found: tried " + where +
                        " (beside the file that names it and its based_on files, then "
                        "$HIL_ARM_CONFIG_PATH and the data folder's configs/)");
}

std::string YamlReader::selfContainedText(const std::string& path) {
  const YAML::Node doc = parse(path);
  if (!doc.IsMap() || !doc["based_on"].IsDefined()) {
    std::ifstream in(path);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }
  YAML::Emitter e;
  e << resolved(path, 0);
  return std::string("# ") + path + " with its based_on files merged\n" + e.c_str() + "\n";
}

YamlReader::YamlReader(YAML::Node node, std::string file, std::string key,
                       std::shared_ptr<const std::vector<std::string>> folders)
    : node_(std::move(node)),
      file_(std::move(file)),
      key_(std::move(key)),
      folders_(folders
                   ? std::move(folders)
                   : std::make_shared<const std::vector<std::string>>(std::vector<std::string>{
                         std::filesystem::path(file_).parent_path().lexically_normal().string()})) {
}

std::string YamlReader::keyPath(const std::string& key) const {
  return key_.empty() ? key : key_ + "." + key;
}

void YamlReader::fail(const std::string& key, const std::string& what) const {
  throw ConfigError(file_, keyPath(key), what);
}

bool YamlReader::has(const std::string& key) const {
  return node_.IsMap() && node_[key].IsDefined() && !node_[key].IsNull();
}

YAML::Node YamlReader::get(const std::string& key) const {
  if (!node_.IsMap()) throw ConfigError(file_, key_, "expected a mapping");
  YAML::Node n = node_[key];
  if (!n.IsDefined() || n.IsNull()) fail(key, "required key is missing");
  return n;
}

YamlReader YamlReader::child(const std::string& key) const {
  YAML::Node n = get(key);
  if (!n.IsMap()) fail(key, "expected a mapping");
  return YamlReader(n, file_, keyPath(key), folders_);
}

std::vector<YamlReader> YamlReader::list(const std::string& key) const {
  YAML::Node n = get(key);
  if (!n.IsSequence()) fail(key, "expected a list");
  std::vector<YamlReader> out;
  for (size_t i = 0; i < n.size(); ++i) {
    out.emplace_back(n[i], file_, keyPath(key) + "[" + std::to_string(i) + "]", folders_);
  }
  return out;
}

namespace {
double asDouble(const YamlReader& r, const YAML::Node& n, const std::string& key) {
  try {
    return n.as<double>();
  } catch (const YAML::Exception&) {
    r.fail(key, "expected a number, got '" + (n.IsScalar() ? n.Scalar() : std::string("?")) + "'");
  }
}

std::string range(double lo, double hi) {
  std::ostringstream s;
  s << "[" << lo << ", " << hi << "]";
  return s.str();
}
}  // namespace

double YamlReader::number(const std::string& key, double lo, double hi) const {
  const double v = asDouble(*this, get(key), key);
  if (!std::isfinite(v)) fail(key, "must be finite");
  if (v < lo || v > hi) {
    std::ostringstream s;
    s << v << " is outside " << range(lo, hi);
    fail(key, s.str());
  }
  return v;
}

double YamlReader::number(const std::string& key, double lo, double hi, double fallback) const {
  return has(key) ? number(key, lo, hi) : fallback;
}

int64_t YamlReader::integer(const std::string& key, int64_t lo, int64_t hi) const {
  YAML::Node n = get(key);
  int64_t v = 0;
  try {
    v = n.as<int64_t>();
  } catch (const YAML::Exception&) {
    fail(key, "expected an integer");
  }
  if (v < lo || v > hi) {
    fail(key, std::to_string(v) + " is outside [" + std::to_string(lo) + ", " + std::to_string(hi) +
                  "]");
  }
  return v;
}

int64_t YamlReader::integer(const std::string& key, int64_t lo, int64_t hi,
                            int64_t fallback) const {
  return has(key) ? integer(key, lo, hi) : fallback;
}

bool YamlReader::boolean(const std::string& key, bool fallback) const {
  if (!has(key)) return fallback;
  try {
    return get(key).as<bool>();
  } catch (const YAML::Exception&) {
    fail(key, "expected true or false");
  }
}

std::string YamlReader::text(const std::string& key) const {
  YAML::Node n = get(key);
  if (!n.IsScalar()) fail(key, "expected a string");
  return n.Scalar();
}

std::string YamlReader::text(const std::string& key, const std::string& fallback) const {
  return has(key) ? text(key) : fallback;
}

std::vector<double> YamlReader::numbers(const std::string& key, size_t count, double lo,
                                        double hi) const {
  YAML::Node n = get(key);
  if (!n.IsSequence() || n.size() != count) {
    fail(key, "expected a list of " + std::to_string(count) + " numbers");
  }
  std::vector<double> out;
  for (size_t i = 0; i < n.size(); ++i) {
    const std::string k = key + "[" + std::to_string(i) + "]";
    const double v = asDouble(*this, n[i], k);
    if (!std::isfinite(v) || v < lo || v > hi)
      fail(k, "must be a finite number in " + range(lo, hi));
    out.push_back(v);
  }
  return out;
}

std::string YamlReader::path(const std::string& key) const {
  return find(text(key), *folders_, file_, keyPath(key));
}

void YamlReader::onlyKeys(const std::vector<std::string>& known) const {
  if (!node_.IsMap()) return;
  for (const auto& kv : node_) {
    const std::string k = kv.first.as<std::string>();
    if (std::find(known.begin(), known.end(), k) == known.end()) fail(k, "unknown key");
  }
}

}  // namespace hil
