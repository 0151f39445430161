// Setup errors name the file and the key.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>

#include "hil/ctl/config/controller_config.h"
#include "hil/emu/config/emulator_config.h"
#include "hil/emu/server/emulator_core.h"
#include "hil/util/config_error.h"
#include "hil/util/yaml_reader.h"
#include "scratch.h"

namespace hil {
namespace {

const std::string kSrc = HIL_SOURCE_DIR;

// Writes the shipped emulator config with one line replaced, into a temp folder that
// also holds the URDF (the config names it relatively).
std::string brokenEmulatorConfig(const std::string& pattern, const std::string& replacement) {
  const auto dir = std::filesystem::path(hil::test::scratchPath("config-test"));
  std::filesystem::create_directories(dir / "emulator");
  std::filesystem::create_directories(dir / "robots");
  std::filesystem::copy_file(kSrc + "/configs/robots/dobdpf_5dof.urdf",
                             dir / "robots/dobdpf_5dof.urdf",
                             std::filesystem::copy_options::overwrite_existing);
  std::ifstream in(kSrc + "/configs/emulator/dobdpf.yaml");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = std::regex_replace(ss.str(), std::regex(pattern), replacement,
                                              std::regex_constants::format_first_only);
  EXPECT_NE(text, ss.str()) << "pattern " << pattern << " did not match";
  const auto path = dir / "emulator/broken.yaml";
  std::ofstream(path) << text;
  return path.string();
}

void expectConfigError(const std::string& path, const std::string& key) {
  try {
    emu::loadEmulatorConfig(path);
    FAIL() << "loaded a broken config";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_EQ(e.key(), key) << e.what();
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos);
  }
}

TEST(ConfigErrors, NameTheFileAndTheKey) {
  expectConfigError(brokenEmulatorConfig("stiffness_nm_per_rad: 3900", "stiffness_nm_per_rad: -3"),
                    "joints[0].stiffness_nm_per_rad");
  expectConfigError(brokenEmulatorConfig("mode: lockstep", "mode: sometimes"), "timing.mode");
  expectConfigError(brokenEmulatorConfig("rate_hz: 250", "rate_hz: .nan"), "sensors[0].rate_hz");
  expectConfigError(brokenEmulatorConfig("kind: probe", "kind: lidar"), "sensors[1].kind");
  expectConfigError(brokenEmulatorConfig("on: flange", "on: elbow"), "sensors[0].trackers[0].on");
  expectConfigError(
      brokenEmulatorConfig("watchdog_periods: 20", "watchdog_periods: 20\nwatchdgo: 3"),
      "watchdgo");
  expectConfigError(brokenEmulatorConfig("home_rad: \\[-0.133732", "home_rad: [-9.0"),
                    "home_rad[0]");
  expectConfigError(brokenEmulatorConfig("drive:", "drive:\n  interface: pwm"), "drive.interface");
  // A digital drive has no analog range: its keys are typos there, not ignored settings.
  expectConfigError(brokenEmulatorConfig("drive:", "drive:\n  interface: digital_torque"),
                    "drive.voltage_limit_v");
}

TEST(ConfigErrors, TheDriveTrainsErrorSourcesAreCheckedWithTheirKeys) {
  expectConfigError(brokenEmulatorConfig("backlash_arcmin: 5.0", "backlash_arcmin: -1"),
                    "joints[0].backlash_arcmin");
  expectConfigError(brokenEmulatorConfig("transmission_error_arcmin: \\[1.0, 0.3\\]",
                                         "transmission_error_arcmin: [1.0]"),
                    "joints[0].transmission_error_arcmin");
  expectConfigError(brokenEmulatorConfig("torque_ripple_rel: 0.01", "torque_ripple_rel: .inf"),
                    "joints[0].torque_ripple_rel");
  expectConfigError(brokenEmulatorConfig("integrator: verlet", "integrator: rk4"),
                    "timing.integrator");
  expectConfigError(brokenEmulatorConfig("axis_tilt_rad: 0.0012", "axis_tilt_rad: 0.5"),
                    "as_built.axis_tilt_rad");
  // Bristles reach the Coulomb level: without one they have nothing to carry.
  expectConfigError(brokenEmulatorConfig("coulomb_friction_nm: 4.0",
                                         "coulomb_friction_nm: 0.0\n    presliding_rad: 1.0e-5"),
                    "joints[0].presliding_rad");
  expectConfigError(brokenEmulatorConfig("stribeck_speed_rad_s: 0.01",
                                         "stribeck_speed_rad_s: 0.01\n    presliding_rad: 0.1"),
                    "joints[0].presliding_rad");
  // A band for a friction that is not there is a typo, not a setting.
  expectConfigError(brokenEmulatorConfig("output_friction_nm: 0.5", "output_friction_nm: 0.0"),
                    "joints[0].output_friction_band_rad_s");
  // A rigid drive train has no reducer spring: no lost motion to give it.
  expectConfigError(
      brokenEmulatorConfig("stiffness_nm_per_rad: 3900\n    spring_damping_nms_per_rad: 6.0",
                           "drive_train: rigid"),
      "joints[0].backlash_arcmin");
}

// The sensors' error sources: out of range, malformed, misspelt, or without what they
// need, each refused by its key.
TEST(ConfigErrors, SensorErrorSourcesAreCheckedByKey) {
  const std::pair<std::string, std::string> bad[] = {
      {"encoder_eccentricity_rad: 9.7e-5", "encoder_eccentricity_rad: -1.0e-5"},
      {"encoder_eccentricity_rad: 9.7e-5", "encoder_eccentricity_rad: 0.5"},
      {"encoder_interpolation_rad: \\[1.9e-5, 9.7e-6\\]", "encoder_interpolation_rad: [1.9e-5]"},
      {"encoder_lines_per_rev: 2048", "encoder_lines_per_rev: 0"},
      {"encoder_lines_per_rev: 2048", "encoder_lines_per_rev: 2000000"},  // beyond the counts
  };
  for (const auto& [pattern, replacement] : bad) {
    const std::string key = "joints[0]." + replacement.substr(0, replacement.find(':'));
    expectConfigError(brokenEmulatorConfig(pattern, replacement), key);
  }
  expectConfigError(brokenEmulatorConfig("encoder_interpolation_rad: \\[1.9e-5, 9.7e-6\\]",
                                         "encoder_interpolation_rad: [1.0, 0]"),
                    "joints[0].encoder_interpolation_rad[0]");
  // An interpolation error has the line period: without it, it has none.
  expectConfigError(brokenEmulatorConfig("    encoder_lines_per_rev: 2048\n", ""),
                    "joints[0].encoder_interpolation_rad");
  const std::pair<std::string, std::string> tracker[] = {
      {"jitter_s: 0.0002", "jitter_s: 0.01"},
      {"jitter_s: 0.0002", "jitter_s: -0.0002"},
      {"noise_reference_distance_m: 1.94", "noise_reference_distance_m: 0"},
      {"noise_reference_distance_m: 1.94", "noise_reference_distance_m: .inf"},
  };
  for (const auto& [pattern, replacement] : tracker) {
    const std::string key = "sensors[0]." + replacement.substr(0, replacement.find(':'));
    expectConfigError(brokenEmulatorConfig(pattern, replacement), key);
  }
  expectConfigError(brokenEmulatorConfig("peak_m: 2.0e-4", "peak_m: 0.5"),
                    "sensors[0].distortion.peak_m");
  expectConfigError(brokenEmulatorConfig("radius_m: 0.5, centre", "radius_m: 0, centre"),
                    "sensors[0].distortion.radius_m");
  expectConfigError(brokenEmulatorConfig("centre_m: \\[0.4, 0.0, 0.1\\]", "centre_m: [0.4, 0.0]"),
                    "sensors[0].distortion.centre_m");
  expectConfigError(brokenEmulatorConfig("peak_m: 2.0e-4", "peek_m: 2.0e-4"),
                    "sensors[0].distortion.peek_m");
  expectConfigError(brokenEmulatorConfig("peak_m: 2.0e-4, ", ""), "sensors[0].distortion.peak_m");
}

TEST(ConfigErrors, AMissingFileIsNamed) {
  EXPECT_THROW(emu::loadEmulatorConfig("/nonexistent/emulator.yaml"), ConfigError);
  try {
    ctl::loadControllerConfig("/nonexistent/controller.yaml");
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.file(), "/nonexistent/controller.yaml");
  }
}

// The tracker-fed laws: without the tracker's calibration, or with the self-weight
// compensation that the tracker would count twice, the config is refused by key.
TEST(ConfigErrors, TrackerLawsNeedTheTrackerAndNoDeflectionCompensation) {
  const auto dir = std::filesystem::path(hil::test::scratchPath("config-ctl")) / "controller";
  std::filesystem::create_directories(dir);
  std::ifstream in(kSrc + "/configs/controller/dobdpf_tracker_dpf.yaml");
  std::stringstream ss;
  ss << in.rdbuf();
  std::string text = std::regex_replace(ss.str(), std::regex("\\.\\./"), kSrc + "/configs/");
  auto expectKey = [&](const std::string& body, const std::string& key) {
    const std::string path = (dir / "broken.yaml").string();
    std::ofstream(path) << body;
    try {
      ctl::loadControllerConfig(path);
      FAIL() << "loaded a broken config";
    } catch (const ConfigError& e) {
      EXPECT_EQ(e.file(), path);
      EXPECT_EQ(e.key(), key) << e.what();
    }
  };
  expectKey(std::regex_replace(text, std::regex("deflection_compensation: false"),
                               "deflection_compensation: true"),
            "feedforward");
  expectKey(std::regex_replace(text, std::regex("\\ntracker:"), "\nunused_tracker:"),
            "unused_tracker");
  const std::string no_tracker = std::regex_replace(
      text, std::regex("tracker:\\n  calibration: .*\\n  t1_in_flange_m: .*\\n"), "");
  EXPECT_NE(no_tracker, text);
  expectKey(no_tracker, "tracker");
}

// The plant judges it (the coupled rotor-link mode); the unit is refused as it is built,
// naming the file and the joint.
void expectRefusedForTheSubstep(const std::string& path, const std::string& key) {
  try {
    emu::EmulatorCore core(emu::loadEmulatorConfig(path));
    FAIL() << "built a unit too stiff for its substep";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_EQ(e.key(), key) << e.what();
    EXPECT_NE(std::string(e.what()).find("substep"), std::string::npos) << e.what();
  }
}

TEST(ConfigErrors, TooStiffForTheSubstepIsRefused) {
  expectRefusedForTheSubstep(
      brokenEmulatorConfig("stiffness_nm_per_rad: 640", "stiffness_nm_per_rad: 5.0e6"),
      "joints[3].stiffness_nm_per_rad");
  // Bristles so short that the rotor rings on them faster than the substep resolves.
  expectRefusedForTheSubstep(
      brokenEmulatorConfig("stribeck_speed_rad_s: 0.01",
                           "stribeck_speed_rad_s: 0.01\n    presliding_rad: 1.0e-9"),
      "joints[0].presliding_rad");
}

// The 2-link arm with its elbow elastic: a mix of drive trains, which Verlet cannot step
// (its default) and Euler can.
TEST(ConfigErrors, AnArmMixingDriveTrainsNeedsEuler) {
  std::ifstream in(kSrc + "/configs/emulator/planar_2link.yaml");
  std::stringstream ss;
  ss << in.rdbuf();
  std::string text =
      std::regex_replace(ss.str(), std::regex("\\.\\./robots/"), kSrc + "/configs/robots/");
  const std::string rigid = "  - drive_train: rigid\n";
  text.replace(text.rfind(rigid), rigid.size(),
               "  - drive_train: elastic\n    stiffness_nm_per_rad: 5000\n");
  const std::string path = hil::test::scratchPath("mixed.yaml");
  std::ofstream(path) << text;
  try {
    emu::EmulatorCore core(emu::loadEmulatorConfig(path));
    ADD_FAILURE() << "built a mixed arm for verlet";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_EQ(e.key(), "timing.integrator") << e.what();
    EXPECT_NE(std::string(e.what()).find("use euler"), std::string::npos) << e.what();
  }
  const std::string timing = "timing:\n";
  text.replace(text.find(timing), timing.size(), timing + "  integrator: euler\n");
  std::ofstream(path) << text;
  EXPECT_NO_THROW(emu::EmulatorCore{emu::loadEmulatorConfig(path)});
}

// based_on: the base's mappings merged key by key, lists and scalars replaced whole, the
// derived file's values winning; a base from any folder; no cycles.
TEST(ConfigErrors, ABasedOnFileMergesKeyByKey) {
  const auto dir = std::filesystem::path(hil::test::scratchPath("based-on"));
  std::filesystem::create_directories(dir / "sub");
  auto write = [&](const std::string& name, const std::string& text) {
    std::ofstream((dir / name).string()) << text;
    return (dir / name).string();
  };
  write("base.yaml", "a: {b: 1, c: 2}\nlist: [1, 2]\nkeep: base\n");
  write("middle.yaml", "based_on: base.yaml\na: {c: 3}\n");
  const std::string derived = write("derived.yaml", "based_on: [middle.yaml]\nlist: [5]\nnew: 7\n");
  const YamlReader r = YamlReader::load(derived);
  EXPECT_EQ(r.child("a").integer("b", 0, 9), 1);
  EXPECT_EQ(r.child("a").integer("c", 0, 9), 3);
  EXPECT_EQ(r.node()["list"].size(), 1u);
  EXPECT_EQ(r.text("keep"), "base");
  EXPECT_EQ(r.integer("new", 0, 9), 7);
  EXPECT_FALSE(r.has("based_on"));
  const std::string text = YamlReader::selfContainedText(derived);
  EXPECT_NE(text.find("keep: base"), std::string::npos) << text;
  EXPECT_EQ(YamlReader::selfContainedText(dir / "base.yaml"),
            "a: {b: 1, c: 2}\nlist: [1, 2]\nkeep: base\n");
  write("sub/other.yaml", "x: 1\n");
  auto refused = [&](const std::string& file, const std::string& what) {
    try {
      YamlReader::load(file);
      ADD_FAILURE() << file << " loaded";
    } catch (const ConfigError& e) {
      EXPECT_EQ(e.key(), "based_on") << e.what();
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  EXPECT_EQ(
      YamlReader::load(write("elsewhere.yaml", "based_on: sub/other.yaml\n")).integer("x", 0, 9),
      1);
  refused(write("missing.yaml", "based_on: nowhere.yaml\n"), "'nowhere.yaml' not found: tried");
  write("loop_a.yaml", "based_on: loop_b.yaml\n");
  refused(write("loop_b.yaml", "based_on: loop_a.yaml\n"), "cycle");
  refused(write("number.yaml", "based_on: {a: 1}\n"), "file name");
  std::filesystem::remove_all(dir);
}

// A config of one's own in any folder: its relative paths are found beside it, beside its
// based_on files (a shipped base's paths mean what they meant there), then along
// $HIL_ARM_CONFIG_PATH and the data folder's configs/; what is not found names every
// place it was looked for.
TEST(ConfigErrors, RelativePathsAreFoundBesideTheFileItsBasesAndAlongTheSearchPath) {
  const auto dir = std::filesystem::path(hil::test::scratchPath("search"));
  std::filesystem::create_directories(dir / "mine");
  auto write = [&](const std::string& name, const std::string& text) {
    std::ofstream((dir / name).string()) << text;
    return (dir / name).string();
  };
  // Based on a shipped controller found along the search path: its robot_urdf
  // (../robots/dobdpf_5dof.urdf) is found beside it, in the shipped configs/controller/.
  const std::string mine =
      write("mine/controller.yaml", "based_on: controller/dobdpf_conventional.yaml\n");
  const YamlReader r = YamlReader::load(mine);
  EXPECT_EQ(std::filesystem::canonical(r.path("robot_urdf")),
            std::filesystem::canonical(kSrc + "/configs/robots/dobdpf_5dof.urdf"));
  // A path in the search path's terms, from a file anywhere.
  EXPECT_EQ(std::filesystem::canonical(
                YamlReader::load(write("mine/urdf.yaml", "robot_urdf: robots/planar_2link.urdf\n"))
                    .path("robot_urdf")),
            std::filesystem::canonical(kSrc + "/configs/robots/planar_2link.urdf"));
  // $HIL_ARM_CONFIG_PATH comes first.
  write("mine/robot.urdf", "<robot/>");
  ::setenv("HIL_ARM_CONFIG_PATH", (dir / "mine").c_str(), 1);
  EXPECT_EQ(YamlReader::load(write("other.yaml", "robot_urdf: robot.urdf\n")).path("robot_urdf"),
            (dir / "mine" / "robot.urdf").string());
  ::unsetenv("HIL_ARM_CONFIG_PATH");
  try {
    (void)YamlReader::load(write("lost.yaml", "robot_urdf: ../robots/none.urdf\n"))
        .path("robot_urdf");
    ADD_FAILURE() << "a missing file was taken";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "robot_urdf");
    EXPECT_NE(std::string(e.what()).find("'../robots/none.urdf' not found: tried " +
                                         (dir.parent_path() / "robots" / "none.urdf").string()),
              std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("$HIL_ARM_CONFIG_PATH"), std::string::npos) << e.what();
  }
  // And a whole controller config loads from a temp folder, based on the shipped one.
  write("mine/gains.yaml",
        "based_on: controller/dobdpf_conventional.yaml\nfeedback_timeout_s: 2.0\n");
  EXPECT_EQ(ctl::loadControllerConfig((dir / "mine" / "gains.yaml").string()).feedback_timeout_s,
            2.0);
  std::filesystem::remove_all(dir);
}

// --set KEY=VALUE reaches a law through its own block, as the file's key would: its
// range checked by the law's reader, an error named by the key; a block another law reads
// is ignored (an experiment's calibration for every controller), a typo is not.
TEST(ConfigErrors, SettingsFromTheCommandLineGoThroughTheLawsOwnBlock) {
  const std::string dob_dpf = kSrc + "/configs/controller/dobdpf_dob_dpf.yaml";
  const std::string conventional = kSrc + "/configs/controller/dobdpf_conventional.yaml";
  auto refusedKey = [](const std::string& file, const std::vector<std::string>& settings) {
    try {
      ctl::loadControllerConfig(file, settings);
    } catch (const ConfigError& e) {
      return e.key();
    }
    return std::string("(taken)");
  };
  EXPECT_EQ(refusedKey(dob_dpf, {"dob.dpf_tau_s=0.02"}), "(taken)");
  EXPECT_EQ(refusedKey(dob_dpf, {"dob.dpf_tau_s=5000"}), "dob.dpf_tau_s");  // 1e-4 .. 1e3
  EXPECT_EQ(refusedKey(dob_dpf, {"dob.dpf_tau=0.02"}), "dob.dpf_tau");      // not a key of dob
  EXPECT_EQ(refusedKey(dob_dpf, {"joints.1.kp=-1"}), "joints[1].kp");
  EXPECT_EQ(refusedKey(dob_dpf, {"joints.9.kp=1"}), "--set joints.9.kp=1");  // 5 joints
  EXPECT_EQ(refusedKey(dob_dpf, {"dob.dpf_tau_s"}), "--set dob.dpf_tau_s");  // no VALUE
  EXPECT_EQ(refusedKey(conventional, {"tracker.calibration=/nonexistent.yaml"}), "(taken)");
  EXPECT_EQ(refusedKey(conventional, {"dbo.dpf_tau_s=0.02"}), "dbo");  // a typo: no law's
  // `law` first: the tracker's block then is the law's, and read (without T1's position).
  EXPECT_EQ(refusedKey(conventional, {"tracker.calibration=/nonexistent.yaml", "law=fully-closed",
                                      "feedforward.deflection_compensation=false"}),
            "tracker.t1_in_flange_m");
  EXPECT_EQ(ctl::loadControllerConfig(conventional, {"feedback_timeout_s=0.25"}).feedback_timeout_s,
            0.25);
}

// The horizontal 2-link arm is the vertical one with another gravity.
TEST(ConfigErrors, TheHorizontalArmIsTheVerticalOneTurned) {
  const auto v = emu::loadEmulatorConfig(kSrc + "/configs/emulator/planar_2link.yaml");
  const auto h = emu::loadEmulatorConfig(kSrc + "/configs/emulator/planar_2link_horizontal.yaml");
  EXPECT_EQ(h.plant.gravity, Eigen::Vector3d(0.0, 9.81, 0.0));
  EXPECT_EQ(v.plant.gravity, Eigen::Vector3d(0.0, 0.0, -9.81));
  EXPECT_EQ(h.plant.home, v.plant.home);
  EXPECT_EQ(h.plant.joints[0].coulomb_friction, v.plant.joints[0].coulomb_friction);
}

}  // namespace
}  // namespace hil
