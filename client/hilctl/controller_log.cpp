#include "hilctl/controller_log.h"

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
  while (log.joints < kMaxJoints && col.count("q_motor" + std::to_string(log.joints + 1))) {
    ++log.joints;
  }
  const size_t c_time = need("time_ns"), c_seg = need("segment"), c_x = need("x_ref");
  std::array<size_t, kMaxJoints> c_t{};
  for (int j = 0; j < log.joints; ++j) {
    c_t[static_cast<size_t>(j)] = need("tau_cmd" + std::to_string(j + 1));
  }
  const bool has_tracker = col.count("t1_valid") > 0;
  const size_t c_t1 = has_tracker ? need("t1_valid") : 0;
  constexpr size_t kTrackerCols = 9;  // valid, time, x, y, z, qw, qx, qy, qz
  const bool has_probe = col.count("probe_valid") > 0;
  const size_t c_probe = has_probe ? need("probe_valid") : 0;

  std::vector<double> v;
  size_t line_no = 1;
  while (std::getline(in, line)) {
    ++line_no;
    const std::vector<std::string> cells = split(line);
    if (cells.size() != header.size()) {
      throw std::runtime_error(path + ":" + std::to_string(line_no) + ": " +
                               std::to_string(cells.size()) + " cells, the header has " +
                               std::to_string(header.size()));
    }
    v.assign(cells.size(), 0.0);
    for (size_t i = 0; i < cells.size(); ++i) {
      try {
        v[i] = std::stod(cells[i]);
      } catch (const std::exception&) {
        throw std::runtime_error(path + ":" + std::to_string(line_no) + ": '" + cells[i] +
                                 "' is not a number");
      }
    }
    log.time_ns.push_back(std::stoll(cells[c_time]));
    log.segment.push_back(static_cast<int>(v[c_seg]));
    log.cartesian_ref.emplace_back(v[c_x], v[c_x + 1], v[c_x + 2]);
    std::array<double, kMaxJoints> tau{};
    for (int j = 0; j < log.joints; ++j) {
      tau[static_cast<size_t>(j)] = v[c_t[static_cast<size_t>(j)]];
    }
    log.torque_command.push_back(tau);
    if (has_probe) log.probe_gap_m.push_back(v[c_probe] != 0.0 ? v[c_probe + 1] : NAN);
    if (!has_tracker) continue;
    for (size_t t = 0; t < 1 + kMaxWorktableTrackers; ++t) {
      const size_t c = c_t1 + t * kTrackerCols;
      if (v[c] == 0.0) continue;  // not valid
      std::vector<TrackerPoint>& dst = t == 0 ? log.t1 : log.worktable[t - 1];
      const int64_t sample_time = std::stoll(cells[c + 1]);
      if (!dst.empty() && dst.back().time_ns == sample_time) continue;
      TrackerPoint p;
      p.time_ns = sample_time;
      p.position = Eigen::Vector3d(v[c + 2], v[c + 3], v[c + 4]);
      p.orientation = Eigen::Quaterniond(v[c + 5], v[c + 6], v[c + 7], v[c + 8]).normalized();
      dst.push_back(p);
    }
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
