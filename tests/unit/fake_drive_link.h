#pragma once
// A drive interface that answers with scripted frames (or errors, or nothing) and keeps
// what it was sent: the interface fake under the SDK's Robot (hil/sdk/drive_link.h).
#include <chrono>
#include <deque>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "hil/sdk/robot_impl.h"
#include "one_joint.h"

namespace hil::test {

class FakeDriveLink : public sdk::DriveLink {
 public:
  explicit FakeDriveLink(HandshakeInfo hs) : hs_(std::move(hs)) {}
  HandshakeInfo connect(const std::string& name, std::chrono::milliseconds) override {
    client_name = name;
    return hs_;
  }
  sdk::ReceiveStatus receive(DriveFeedbackFrame& fb, WireError& e,
                             std::chrono::milliseconds) override {
    if (script.empty()) return sdk::ReceiveStatus::kTimeout;
    const auto next = script.front();
    script.pop_front();
    if (next.second.code != ErrorCode::kUnspecified) {
      e = next.second;
      return sdk::ReceiveStatus::kError;
    }
    fb = next.first;
    return sdk::ReceiveStatus::kFeedback;
  }
  bool send(const DriveCommandFrame& c) override {
    sent.push_back(c);
    return true;
  }
  void goodbye() override { ++goodbyes; }

  //! The next feedback: `counts` at every joint, at `time_ns`.
  void push(int64_t counts, int64_t time_ns, uint32_t fault_word = 0) {
    DriveFeedbackFrame f;
    f.joint_count = hs_.dof();
    for (int i = 0; i < hs_.dof(); ++i) f.encoder_counts[static_cast<size_t>(i)] = counts;
    f.drive_time_ns = time_ns;
    f.sequence = sent.size() + script.size();
    f.fault_word = fault_word;
    script.push_back({f, {}});
  }
  std::deque<std::pair<DriveFeedbackFrame, WireError>> script;
  std::vector<DriveCommandFrame> sent;
  int goodbyes = 0;
  std::string client_name;

 private:
  HandshakeInfo hs_;
};

//! A Robot over a FakeDriveLink whose first feedback (after the handshake) is scripted.
struct FakeRobot {
  explicit FakeRobot(const HandshakeInfo& hs = ctl::oneJoint(), uint32_t first_fault_word = 0) {
    auto owned = std::make_unique<FakeDriveLink>(hs);
    link = owned.get();
    link->push(0, 0, first_fault_word);
    robot = std::make_unique<hil_arm::Robot>(
        sdk::connectRobot(std::move(owned), "fake", std::chrono::milliseconds(10)));
  }
  FakeDriveLink* link;  // owned by robot
  std::unique_ptr<hil_arm::Robot> robot;
};

}  // namespace hil::test
