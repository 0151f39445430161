// hilctl watch against a real daemon: --count frames into a pipe, one line each, and on
// a pseudo-terminal (util-linux's script) the block redrawn in place; a daemon that is
// not there is a clear failure. No wall-clock bounds: --count ends every run.
#include <gtest/gtest.h>

#include <sstream>

#include "daemon_fixture.h"
#include "scratch.h"
#include "slurp.h"

namespace hil::test {
namespace {

const std::string kBin = HIL_BIN_DIR;

std::vector<std::string> linesOf(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

class Watch : public DaemonFixture {
 protected:
  std::string out(const std::string& what) { return scratchPath("watch-" + what); }
  int run(const std::vector<std::string>& argv, const std::string& log) {
    return ChildProcess::start(argv, log).wait(std::chrono::minutes(2)).value_or(-1);
  }
};

TEST_F(Watch, IntoAPipeEachFrameIsOneLineWithTheClockTheLeaseAndTheFaultWord) {
  const std::string log = out("pipe.txt");
  ASSERT_EQ(
      run({kBin + "/hilctl", "--emulator", session_, "watch", "--count", "3", "--rate", "20"}, log),
      0)
      << slurp(log);
  const auto lines = linesOf(slurp(log));
  ASSERT_EQ(lines.size(), 3u) << slurp(log);
  for (const auto& line : lines) {
    EXPECT_EQ(line.rfind("t=", 0), 0u) << line;
    EXPECT_NE(line.find("lease=free"), std::string::npos) << line;
    EXPECT_NE(line.find("fault=0x0(none)"), std::string::npos) << line;
    EXPECT_EQ(line.find('\x1b'), std::string::npos) << line;
  }
}

TEST_F(Watch, OnATerminalTheBlockIsRedrawnInPlace) {
  const std::string log = out("tty.txt");
  const std::string command =
      kBin + "/hilctl --emulator " + session_ + " watch --count 3 --rate 20";
  ASSERT_EQ(run({"/usr/bin/script", "-qec", command, "/dev/null"}, log), 0) << slurp(log);
  const std::string text = slurp(log);
  size_t blocks = 0;
  for (size_t at = text.find("fault word  0x00000000 (none)"); at != std::string::npos;
       at = text.find("fault word  0x00000000 (none)", at + 1))
    ++blocks;
  EXPECT_EQ(blocks, 3u) << text;
  EXPECT_NE(text.find("\x1b[10F\x1b[J"), std::string::npos) << "no redraw in place: " << text;
  EXPECT_NE(text.find("lease       free"), std::string::npos) << text;
}

TEST_F(Watch, WithoutADaemonItFailsWithAClearMessage) {
  const std::string log = out("absent.txt");
  EXPECT_EQ(run({kBin + "/hilctl", "--emulator", session_ + "-absent", "--timeout-ms", "200",
                 "watch", "--count", "1"},
                log),
            1);
  EXPECT_NE(slurp(log).find("watch: no daemon answers on " + session_ + "-absent"),
            std::string::npos)
      << slurp(log);
}

}  // namespace
}  // namespace hil::test
