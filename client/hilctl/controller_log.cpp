#include "hilctl/controller_log.h"

#include "hil/log/controller_log_columns.h"

#include <cmath>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

namespace hil::client {
namespace {

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  std::istringstream s(line);
  while (std::getline(s, cell, ',')) out.push_back(cell);
  return out;
}

}  // namespace

namespace {

// A sensor's columns: NAME_valid, NAME_time_ns, then its values.
struct SensorColumns {
  std::string name;
  size_t valid;
  size_t values;  // how many follow time_ns
};

std::vector<SensorColumns> sensorColumns(const std::vector<std::string>& header) {
  std::vector<SensorColumns> out;
  const std::string valid = "_valid", time = "_time_ns";
  for (size_t i = 0; i + 1 < header.size(); ++i) {
    const std::string& h = header[i];
    if (h.size() <= valid.size() || h.compare(h.size() - valid.size(), valid.size(), valid) != 0) {
      continue;
    }
    const std::string name = h.substr(0, h.size() - valid.size());
    if (header[i + 1] != log::sensorColumn(name, "time_ns")) continue;
    size_t n = 0;
    while (i + 2 + n < header.size() && header[i + 2 + n].rfind(name + "_", 0) == 0 &&
           header[i + 2 + n].find("_valid") == std::string::npos) {
      ++n;
    }
    out.push_back({name, i, n});
  }
  return out;
}

double cell(const std::vector<std::string>& cells, size_t i, const std::string& where) {
  try {
    return std::stod(cells[i]);
  } catch (const std::exception&) {
    throw std::runtime_error(where + ": '" + cells[i] + "' is not a number");
  }
}

void readSensors(const std::vector<SensorColumns>& sensors, const std::vector<std::string>& cells,
                 const std::string& where, ControllerLog& log) {
  for (const SensorColumns& s : sensors) {
    const bool valid = cell(cells, s.valid, where) != 0.0;
    if (s.values == 1) {
      log.scalars[s.name].push_back(valid ? cell(cells, s.valid + 2, where) : NAN);
      continue;
    }
    if (s.values != 7 || !valid) continue;  // a pose: x, y, z, qw, qx, qy, qz
    std::vector<TrackerPoint>& dst = log.poses[s.name];
    const int64_t sample_time = std::stoll(cells[s.valid + 1]);
    if (!dst.empty() && dst.back().time_ns == sample_time) continue;
    double v[7];
    for (size_t k = 0; k < 7; ++k) v[k] = cell(cells, s.valid + 2 + k, where);
    dst.push_back({sample_time, Eigen::Vector3d(v[0], v[1], v[2]),
                   Eigen::Quaterniond(v[3], v[4], v[5], v[6]).normalized()});
  }
}

}  // namespace

const std::vector<TrackerPoint>& ControllerLog::pose(const std::string& name) const {
  const auto it = poses.find(name);
  if (it == poses.end() || it->second.empty()) {
    throw std::runtime_error(file + ": no valid samples of sensor '" + name + "'");
  }
  return it->second;
}

const std::vector<double>& ControllerLog::scalar(const std::string& name) const {
  const auto it = scalars.find(name);
  if (it == scalars.end()) throw std::runtime_error(file + ": no sensor '" + name + "'");
  return it->second;
}

namespace {

// The key of `law` for a signal: its column without the "law_" prefix.
std::string lawKey(const std::string& name, const std::string& unit) {
  return log::lawColumn(name, unit).substr(log::lawColumn("", "").size());
}

}  // namespace

bool ControllerLog::hasLawSignal(const std::string& name, const std::string& unit) const {
  return law.count(lawKey(name, unit)) != 0;
}

const std::vector<double>& ControllerLog::lawSignal(const std::string& name,
                                                    const std::string& unit) const {
  const std::string column = log::lawColumn(name, unit);
  const auto it = law.find(lawKey(name, unit));
  if (it == law.end()) throw std::runtime_error(file + ": no column '" + column + "'");
  return it->second;
}

ControllerLog readControllerLog(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read controller log " + path);
  std::string line;
  if (!std::getline(in, line)) throw std::runtime_error(path + ": empty controller log");
  const std::vector<std::string> header = split(line);
  std::map<std::string, size_t> col;
  for (size_t i = 0; i < header.size(); ++i) col[header[i]] = i;
  auto need = [&](const std::string& name) {
    const auto it = col.find(name);
    if (it == col.end()) throw std::runtime_error(path + ": no column '" + name + "'");
    return it->second;
  };
  ControllerLog log;
  log.file = path;
  while (log.joints < kMaxJoints && col.count(log::jointColumn(log::kJointMeasured, log.joints)))
    ++log.joints;
  const size_t c_time = need("time_ns"), c_seg = need("segment"),
               c_x = need(log::kCartesianColumns[0]);
  std::array<size_t, kMaxJoints> c_t{}, c_qr{}, c_qm{};
  for (int j = 0; j < log.joints; ++j) {
    c_t[static_cast<size_t>(j)] = need(log::jointColumn(log::kJointTorque, j));
    c_qr[static_cast<size_t>(j)] = need(log::jointColumn(log::kJointReference, j));
    c_qm[static_cast<size_t>(j)] = need(log::jointColumn(log::kJointMeasured, j));
  }
  const std::vector<SensorColumns> sensors = sensorColumns(header);
  std::vector<std::pair<size_t, std::vector<double>*>> law;
  const std::string prefix = log::lawColumn("", "");
  for (size_t i = 0; i < header.size(); ++i) {
    if (header[i].rfind(prefix, 0) == 0)
      law.emplace_back(i, &log.law[header[i].substr(prefix.size())]);
  }
  for (size_t line_no = 2; std::getline(in, line); ++line_no) {
    const std::vector<std::string> cells = split(line);
    const std::string where = path + ":" + std::to_string(line_no);
    if (cells.size() != header.size()) {
      throw std::runtime_error(where + ": " + std::to_string(cells.size()) +
                               " cells, the header has " + std::to_string(header.size()));
    }
    log.time_ns.push_back(std::stoll(cells[c_time]));
    log.segment.push_back(static_cast<int>(cell(cells, c_seg, where)));
    log.cartesian_ref.emplace_back(cell(cells, c_x, where), cell(cells, c_x + 1, where),
                                   cell(cells, c_x + 2, where));
    auto joints = [&](const std::array<size_t, kMaxJoints>& c) {
      std::array<double, kMaxJoints> v{};
      for (size_t j = 0; j < static_cast<size_t>(log.joints); ++j) v[j] = cell(cells, c[j], where);
      return v;
    };
    log.torque_command.push_back(joints(c_t));
    log.q_ref.push_back(joints(c_qr));
    log.q_motor.push_back(joints(c_qm));
    readSensors(sensors, cells, where, log);
    for (auto& [c, values] : law) values->push_back(cell(cells, c, where));
  }
  return log;
}

std::vector<SummaryWindow> readSummaryWindows(const std::string& summary_json) {
  std::ifstream in(summary_json);
  if (!in) throw std::runtime_error("hil-controller wrote no summary " + summary_json);
  const nlohmann::json j = nlohmann::json::parse(in);
  std::vector<SummaryWindow> out;
  for (const auto& w : j.at("windows")) {
    SummaryWindow s;
    s.tag = w.at("tag");
    s.type = w.at("type");
    s.segment = w.at("segment");
    s.t_start_ns = w.at("t_start_ns");
    s.t_end_ns = w.at("t_end_ns");
    const auto& c = w.at("center_m");
    s.center = Eigen::Vector3d(c[0], c[1], c[2]);
    s.radius = w.at("radius_m");
    out.push_back(s);
  }
  return out;
}

SummaryWindow findWindow(const std::vector<SummaryWindow>& windows, const std::string& tag,
                         const std::string& file) {
  const SummaryWindow* found = nullptr;
  for (const SummaryWindow& w : windows) {
    if (w.tag != tag) continue;
    if (found) throw std::runtime_error(file + ": more than one segment tagged '" + tag + "'");
    found = &w;
  }
  if (!found) throw std::runtime_error(file + ": no segment tagged '" + tag + "'");
  return *found;
}

}  // namespace hil::client
