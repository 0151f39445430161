// The drive SDK as a lab uses it: `cmake --install` into a temporary prefix, the C++
// example configured and built there from a copy of its folder with find_package(hil_arm)
// only (no path into this source tree), and the Python example on the installed package;
// both drive hil-emulator over ipc:// and shm:// and hil-bridge's fake drives, exit 0
// with their drives off, and the two, from the same reset of a lockstep daemon, make the
// same run bit for bit (the daemon's recordings of them export to the same bytes).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cctype>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "await_output.h"
#include "daemon_fixture.h"
#include "scratch.h"
#include "slurp.h"

namespace hil::test {
namespace {

namespace fs = std::filesystem;
const std::string kBin = HIL_BIN_DIR;
const std::string kSrc = HIL_SOURCE_DIR;

// Under the sanitizers libhil_arm is instrumented: what links it must be too (the C++
// example) or load their runtimes first (Python), else it crashes at its first call.
#if defined(__SANITIZE_ADDRESS__)
constexpr bool kSanitized = true;
#else
constexpr bool kSanitized = false;
#endif
const std::string kSanitizeFlags = "-fsanitize=address,undefined -fno-omit-frame-pointer";

int run(const std::vector<std::string>& argv, const std::string& out) {
  return ChildProcess::start(argv, out).wait(std::chrono::minutes(5)).value_or(-1);
}

// One install and one build of the example for the whole suite.
struct Installed {
  std::string prefix, example;
  bool ok = false;
  std::string why;
};
Installed& installed() {
  static Installed i = [] {
    Installed r;
    const std::string root = scratchPath("sdk");
    fs::remove_all(root);
    fs::create_directories(root);
    r.prefix = root + "/prefix";
    const std::string log = root + "/install.log";
    if (run({HIL_CMAKE, "--install", HIL_BUILD_DIR, "--prefix", r.prefix}, log) != 0) {
      r.why = "install: " + slurp(log);
      return r;
    }
    // The example's folder, copied out: it knows only the installed package.
    const std::string src = root + "/joint_pd", build = root + "/joint_pd-build";
    fs::copy(kSrc + "/examples/cpp/joint_pd", src, fs::copy_options::recursive);
    std::vector<std::string> configure{HIL_CMAKE,
                                       "-S",
                                       src,
                                       "-B",
                                       build,
                                       "-DCMAKE_PREFIX_PATH=" + r.prefix,
                                       "-DCMAKE_BUILD_TYPE=Release"};
    if (kSanitized) {
      configure.push_back("-DCMAKE_CXX_FLAGS=" + kSanitizeFlags);
      configure.push_back("-DCMAKE_EXE_LINKER_FLAGS=" + kSanitizeFlags);
    }
    if (run(configure, root + "/configure.log") != 0 ||
        run({HIL_CMAKE, "--build", build}, root + "/build.log") != 0) {
      r.why = "example: " + slurp(root + "/configure.log") + slurp(root + "/build.log");
      return r;
    }
    r.example = build + "/joint_pd";
    r.ok = true;
    return r;
  }();
  return i;
}

// "cycles N, rate R cycles/s" as the last line.
bool endsWithCycles(const std::string& out, long n) {
  const std::regex line("cycles " + std::to_string(n) + ", rate [0-9]+ cycles/s\n$");
  return std::regex_search(out, line);
}

class SdkExamples : public OverDriveTransports<> {
 protected:
  void SetUp() override {
    OverDriveTransports<>::SetUp();
    if (!installed().ok) FAIL() << installed().why;
  }
  std::vector<std::string> cpp(int cycles) const {
    return {installed().example, "--drive", drive_, "--cycles", std::to_string(cycles)};
  }
  std::vector<std::string> python(int cycles) const {
    std::vector<std::string> argv{"/usr/bin/env",
                                  "PYTHONPATH=" + installed().prefix + "/share/hil-arm/python"};
    if (kSanitized) {
      argv.push_back("LD_PRELOAD=" + runtime("libasan.so") + ":" + runtime("libubsan.so"));
      argv.push_back("ASAN_OPTIONS=detect_leaks=0");  // Python's own allocations stay
    }
    const std::vector<std::string> rest{"/usr/bin/python3", kSrc + "/examples/python/joint_pd.py",
                                        "--drive",          drive_,
                                        "--cycles",         std::to_string(cycles)};
    argv.insert(argv.end(), rest.begin(), rest.end());
    return argv;
  }
  // The sanitizer runtime `name` of the compiler, for LD_PRELOAD.
  static std::string runtime(const std::string& name) {
    const std::string out = scratchPath("runtime");
    (void)run({"/usr/bin/g++", "-print-file-name=" + name}, out);
    std::string path = slurp(out);
    while (!path.empty() && std::isspace(static_cast<unsigned char>(path.back()))) path.pop_back();
    return path;
  }
  std::string out(const std::string& what) const { return scratchPath("sdk-" + what); }
  void expectDrivesOffAndNoLease() {
    session::SessionClient s(ctx_, session_, std::chrono::milliseconds(5000));
    EXPECT_TRUE(pollUntil([&] { return !s.status().controller_connected; }));
    EXPECT_FALSE(s.status().drives_enabled);
  }
};

TEST_P(SdkExamples, TheCppAndPythonExamplesRunAgainstTheEmulatorWithTheirDrivesOffAfter) {
  const std::string c = out("cpp.out"), p = out("py.out");
  ASSERT_EQ(run(cpp(2000), c), 0) << slurp(c);
  EXPECT_TRUE(endsWithCycles(slurp(c), 2000)) << slurp(c);
  expectDrivesOffAndNoLease();
  ASSERT_EQ(run(python(2000), p), 0) << slurp(p);
  EXPECT_TRUE(endsWithCycles(slurp(p), 2000)) << slurp(p);
  expectDrivesOffAndNoLease();
}

TEST_P(SdkExamples, FromTheSameResetBothMakeTheSameRunBitForBit) {
  const std::string dir = out("same");
  fs::create_directories(dir);
  auto record = [&](const std::vector<std::string>& argv, const std::string& name) {
    const std::string rec = dir + "/" + name + ".hilrec", o = dir + "/" + name + ".out";
    EXPECT_EQ(hilctl({"reset"}, o), 0) << slurp(o);
    EXPECT_EQ(hilctl({"record", "start", rec}, o), 0) << slurp(o);
    EXPECT_EQ(run(argv, o), 0) << slurp(o);
    EXPECT_EQ(hilctl({"record", "stop"}, o), 0) << slurp(o);
    EXPECT_EQ(hilctl({"record", "export", rec, "--csv", rec + ".csv"}, o), 0) << slurp(o);
    // Without the first column: the daemon's period count, which runs on across resets.
    std::ifstream in(rec + ".csv");
    std::string periods;
    for (std::string line; std::getline(in, line);)
      periods += line.substr(line.find(',') + 1) + "\n";
    return periods;
  };
  const std::string from_cpp = record(cpp(1500), "cpp"), from_py = record(python(1500), "py");
  EXPECT_GT(from_cpp.size(), 100000u);
  EXPECT_TRUE(from_cpp == from_py) << "the C++ and Python examples' runs differ";
}

INSTANTIATE_TEST_SUITE_P(Transports, SdkExamples, ::testing::ValuesIn(kDriveTransports));

// Without CMake: pkg-config's flags build the same example, and it runs.
TEST_F(DaemonFixture, PkgConfigGivesTheFlagsThatBuildAController) {
  if (!installed().ok) FAIL() << installed().why;
  const std::string dir = scratchPath("sdk-pc");
  fs::create_directories(dir);
  const std::string flags = dir + "/flags", bin = dir + "/joint_pd";
  ASSERT_EQ(run({"/usr/bin/env", "PKG_CONFIG_PATH=" + installed().prefix + "/lib/pkgconfig",
                 "pkg-config", "--cflags", "--libs", "hil-arm-drive"},
                flags),
            0)
      << slurp(flags);
  const std::string text = slurp(flags);
  EXPECT_NE(text.find("-lhil_arm"), std::string::npos) << text;
  std::vector<std::string> argv{
      "/usr/bin/g++",
      "-std=c++17",
      "-o",
      bin,
      kSrc + "/examples/cpp/joint_pd/main.cpp",
      "-DHIL_ARM_DEFAULT_URDF=\"" + kSrc + "/configs/robots/dobdpf_5dof.urdf\""};
  std::istringstream words(text);
  for (std::string w; words >> w;) argv.push_back(w);
  if (kSanitized) {
    std::istringstream flags_of(kSanitizeFlags);
    for (std::string w; flags_of >> w;) argv.push_back(w);
  }
  ASSERT_EQ(run(argv, dir + "/cc.log"), 0) << slurp(dir + "/cc.log");
  EXPECT_EQ(run({bin, "--drive", drive_, "--cycles", "100"}, dir + "/run.out"), 0)
      << slurp(dir + "/run.out");
}

// Against the bridge's fake drives (realtime, as a real arm): the same binary, unchanged.
TEST(SdkExamplesOnTheBridge, TheCppExampleDrivesTheFakeBackEnd) {
  if (!installed().ok) FAIL() << installed().why;
  const std::string dir = scratchPath("sdk-bridge");
  fs::create_directories(dir);
  const std::string drive = uniqueEndpoint("bridge-drive"),
                    session = uniqueEndpoint("bridge-session");
  ChildProcess bridge =
      ChildProcess::start({kBin + "/hil-bridge", kSrc + "/configs/bridge/fake.yaml", "--drive",
                           drive, "--session", session, "--no-rt-priority"},
                          dir + "/bridge.log");
  zmq::context_t ctx(1);
  ASSERT_TRUE(sessionAnswers(ctx, session)) << slurp(dir + "/bridge.log");
  const std::string o = dir + "/cpp.out";
  EXPECT_EQ(run({installed().example, "--drive", drive, "--cycles", "1000"}, o), 0) << slurp(o);
  EXPECT_TRUE(endsWithCycles(slurp(o), 1000)) << slurp(o);
  EXPECT_EQ(bridge.stop(), 0);
}

}  // namespace
}  // namespace hil::test
