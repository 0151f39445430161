// A joint PD with gravity compensation, holding the pose it starts in, written against the
// drive SDK only: the same binary drives hil-emulator or a real arm behind hil-bridge.
//   joint_pd --drive EP --cycles N [--urdf FILE] [--kp NM_PER_RAD] [--kd NMS_PER_RAD]
#include <hil_arm/model.h>
#include <hil_arm/robot.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <string>

int main(int argc, char** argv) {
  std::string drive = "ipc:///tmp/hil-drive", urdf = HIL_ARM_DEFAULT_URDF;
  long cycles = 1000;
  double kp = 200.0, kd = 10.0;  // [N m/rad], [N m s/rad] at every joint
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string key = argv[i], value = argv[i + 1];
    if (key == "--drive")
      drive = value;
    else if (key == "--cycles")
      cycles = std::stol(value);
    else if (key == "--urdf")
      urdf = value;
    else if (key == "--kp")
      kp = std::stod(value);
    else if (key == "--kd")
      kd = std::stod(value);
    else
      return std::fprintf(stderr, "joint_pd: unknown option %s\n", argv[i]), 2;
  }
  try {
    hil_arm::ConnectOptions options;
    options.name = "joint_pd";
    hil_arm::Robot robot(drive, options);
    const hil_arm::Model model(urdf);
    if (model.dof() != robot.info().dof()) {
      return std::fprintf(stderr, "joint_pd: %s has %d joints, the drives %d\n", urdf.c_str(),
                          model.dof(), robot.info().dof()),
             1;
    }
    const hil_arm::JointVector goal = robot.read().q;
    hil_arm::JointVector q_prev = goal, qd = hil_arm::JointVector::Zero(goal.size());
    const auto start = std::chrono::steady_clock::now();
    const uint64_t n = robot.control([&](const hil_arm::RobotState& s, double period_s) {
      qd = 0.8 * qd + 0.2 * (s.q - q_prev) / period_s;  // the encoders' rate, filtered
      q_prev = s.q;
      hil_arm::Torques t(kp * (goal - s.q) - kd * qd + model.gravity(s.q));
      return s.cycle + 1 >= static_cast<uint64_t>(cycles) ? t.finish() : t;
    });
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    robot.stop();
    std::printf("cycles %llu, rate %.0f cycles/s\n", static_cast<unsigned long long>(n),
                n / seconds);
    return 0;
  } catch (const hil_arm::Exception& e) {
    return std::fprintf(stderr, "joint_pd: %s\n", e.what()), 1;
  }
}
