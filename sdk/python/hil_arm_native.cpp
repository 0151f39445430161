// _hil_arm: the drive SDK for Python (hil_arm.drive and hil_arm.model re-export it). The
// same library as C++: every transport, CURVE, the typed errors (as exception classes
// with their data), numpy arrays in and out. The GIL is released while a call waits for
// the drive interface; a Ctrl-C that arrives meanwhile stops the robot (drives off, the
// lease released) and is raised as KeyboardInterrupt.
#include <pybind11/eigen.h>
#include <pybind11/functional.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "hil_arm/model.h"
#include "hil_arm/robot.h"

namespace py = pybind11;
using namespace hil_arm;  // NOLINT: the binding names every type of the SDK

namespace {

// The Python classes of the exception hierarchy, by C++ type.
struct Errors {
  py::object base, network, handshake_timeout, curve_refused, feedback_lost, connection_closed,
      protocol, incompatible_version, wrong_channel, lease_held, command_refused, control,
      drive_fault, interrupted;
};
Errors* g_errors = nullptr;

py::object newError(py::module_& m, const char* name, const py::object& base, const char* doc) {
  py::object type = py::reinterpret_steal<py::object>(PyErr_NewExceptionWithDoc(
      (std::string("_hil_arm.") + name).c_str(), doc, base.ptr(), nullptr));
  m.attr(name) = type;
  return type;
}

// Raises `type` with the message and `attributes`.
void raise(const py::object& type, const std::exception& e, const py::dict& attributes = {}) {
  py::object instance = type(e.what());
  for (const auto& [key, value] : attributes) instance.attr(key) = value;
  PyErr_SetObject(type.ptr(), instance.ptr());
}

void translate(std::exception_ptr p) {
  const Errors& t = *g_errors;
  try {
    std::rethrow_exception(p);
  } catch (const LeaseHeld& e) {
    raise(t.lease_held, e, py::dict(py::arg("holder") = e.holder()));
  } catch (const CommandRefused& e) {
    raise(t.command_refused, e,
          py::dict(py::arg("code") = e.code(), py::arg("code_name") = e.codeName()));
  } catch (const DriveFault& e) {
    raise(t.drive_fault, e, py::dict(py::arg("fault_word") = e.faultWord()));
  } catch (const Interrupted& e) {
    raise(t.interrupted, e, py::dict(py::arg("signal") = e.signal()));
  } catch (const HandshakeTimeout& e) {
    raise(t.handshake_timeout, e);
  } catch (const CurveRefused& e) {
    raise(t.curve_refused, e);
  } catch (const FeedbackLost& e) {
    raise(t.feedback_lost, e);
  } catch (const ConnectionClosed& e) {
    raise(t.connection_closed, e);
  } catch (const NetworkException& e) {
    raise(t.network, e);
  } catch (const IncompatibleVersion& e) {
    raise(t.incompatible_version, e);
  } catch (const WrongChannel& e) {
    raise(t.wrong_channel, e);
  } catch (const ProtocolException& e) {
    raise(t.protocol, e);
  } catch (const ControlException& e) {
    raise(t.control, e);
  } catch (const Exception& e) {
    raise(t.base, e);
  }
}

void bindErrors(py::module_& m) {
  static Errors t;
  g_errors = &t;
  t.base = newError(m, "Error", py::reinterpret_borrow<py::object>(PyExc_RuntimeError),
                    "Every error of the drive SDK; the drives are off and the lease released.");
  t.network = newError(m, "NetworkError", t.base, "No drive interface, or the connection failed.");
  t.handshake_timeout = newError(m, "HandshakeTimeout", t.network, "No handshake in time.");
  t.curve_refused = newError(m, "CurveRefused", t.network, "CURVE required or the key refused.");
  t.feedback_lost = newError(m, "FeedbackLost", t.network, "No feedback within the timeout.");
  t.connection_closed = newError(m, "ConnectionClosed", t.network, "The server ended it.");
  t.protocol = newError(m, "ProtocolError", t.base, "The endpoint speaks something else.");
  t.incompatible_version = newError(m, "IncompatibleVersion", t.protocol, "Another version.");
  t.wrong_channel = newError(m, "WrongChannel", t.protocol, "Not a drive endpoint.");
  t.lease_held = newError(m, "LeaseHeld", t.base, "Another controller holds the drives (.holder).");
  t.command_refused = newError(m, "CommandRefused", t.base, "A typed refusal (.code, .code_name).");
  t.control = newError(m, "ControlError", t.base, "The control loop stopped.");
  t.drive_fault = newError(m, "DriveFault", t.control, "A latched fault (.fault_word).");
  t.interrupted = newError(m, "Interrupted", t.base, "SIGINT or SIGTERM ended the loop (.signal).");
  py::register_exception_translator(translate);
}

// A call that waits for the drive interface, without the GIL. A Ctrl-C in Python's own
// handler meanwhile stops the robot and is raised.
template <typename F>
auto waiting(Robot& robot, F call) -> decltype(call()) {
  using R = std::remove_reference_t<decltype(call())>;
  std::exception_ptr failure;
  R* result = nullptr;
  {
    py::gil_scoped_release release;
    try {
      result = &call();
    } catch (...) {
      failure = std::current_exception();
    }
  }
  if (PyErr_CheckSignals() != 0) {
    robot.stop();
    throw py::error_already_set();
  }
  if (failure) std::rethrow_exception(failure);
  return *result;
}

void bindInfo(py::module_& m) {
  py::class_<SensorSample>(m, "SensorSample", "The newest sample of one sensor.")
      .def_readonly("valid", &SensorSample::valid)
      .def_readonly("time_ns", &SensorSample::sample_time_ns)
      .def_property_readonly("values", [](const SensorSample& s) {
        return Eigen::VectorXd(Eigen::Map<const Eigen::VectorXd>(s.values.data(), s.value_count));
      });
  py::class_<JointInfo>(m, "JointInfo")
      .def_readonly("name", &JointInfo::name)
      .def_readonly("encoder_counts_per_rev", &JointInfo::encoder_counts_per_rev)
      .def_readonly("gear_ratio", &JointInfo::gear_ratio)
      .def_readonly("rated_torque_nm", &JointInfo::rated_torque_nm)
      .def_readonly("voltage_limit_v", &JointInfo::voltage_limit_v)
      .def_readonly("max_torque_permille", &JointInfo::max_torque_permille);
  py::class_<SensorInfo>(m, "SensorInfo")
      .def_readonly("kind", &SensorInfo::kind)
      .def_readonly("name", &SensorInfo::name)
      .def_readonly("mounted_on", &SensorInfo::mounted_on)
      .def_readonly("frame", &SensorInfo::frame)
      .def_readonly("rate_hz", &SensorInfo::rate_hz)
      .def_readonly("latency_s", &SensorInfo::latency_s)
      .def_readonly("channels", &SensorInfo::channels)
      .def_readonly("units", &SensorInfo::units);
  py::class_<RobotInfo>(m, "RobotInfo", "What the drive interface said in its handshake.")
      .def_readonly("robot_name", &RobotInfo::robot_name)
      .def_readonly("joints", &RobotInfo::joints)
      .def_readonly("sensors", &RobotInfo::sensors)
      .def_readonly("control_period_ns", &RobotInfo::control_period_ns)
      .def_property_readonly("control_period_s", &RobotInfo::controlPeriodS)
      .def_property_readonly("dof", &RobotInfo::dof)
      .def_readonly("watchdog_periods", &RobotInfo::watchdog_periods)
      .def_readonly("fault_word", &RobotInfo::fault_word)
      .def_readonly("drive_interface", &RobotInfo::drive_interface)
      .def_property_readonly("timing_mode",
                             [](const RobotInfo& i) {
                               return i.timing_mode == TimingMode::kRealtime ? "realtime"
                                                                             : "lockstep";
                             })
      .def_property_readonly("command_interface",
                             [](const RobotInfo& i) {
                               return i.command_interface == CommandInterface::kDigitalTorque
                                          ? "digital_torque"
                                          : "analog_voltage";
                             })
      .def("max_torque_nm", &RobotInfo::maxTorqueNm, py::arg("joint"));
}

void bindState(py::module_& m) {
  py::class_<RobotState>(m, "RobotState", "The drive interface's state at one period (SI units).")
      .def_readonly("cycle", &RobotState::cycle)
      .def_readonly("time_ns", &RobotState::time_ns)
      .def_readonly("sequence", &RobotState::sequence)
      .def_readonly("q", &RobotState::q)
      .def_readonly("tau_applied", &RobotState::tau_applied)
      .def_readonly("saturated", &RobotState::saturated)
      .def_readonly("fault_word", &RobotState::fault_word)
      .def_property_readonly("encoder_counts",
                             [](const RobotState& s) {
                               return std::vector<int64_t>(s.encoder_counts.begin(),
                                                           s.encoder_counts.begin() + s.dof());
                             })
      .def_property_readonly("status",
                             [](const RobotState& s) {
                               return std::vector<uint32_t>(s.status.begin(),
                                                            s.status.begin() + s.dof());
                             })
      .def_property_readonly("sensors",
                             [](const RobotState& s) {
                               return std::vector<SensorSample>(s.sensors.begin(),
                                                                s.sensors.begin() + s.sensor_count);
                             })
      .def("sensor", &RobotState::sensor, py::arg("name"), py::return_value_policy::copy);
  py::class_<Torques>(m, "Torques", "A callback's answer: joint torques [N m], or the end.")
      .def(py::init([](const JointVector& tau, bool finished) {
             Torques t(tau);
             t.finished = finished;
             return t;
           }),
           py::arg("tau_nm"), py::arg("finished") = false)
      .def_readwrite("tau_nm", &Torques::tau_nm)
      .def_readwrite("finished", &Torques::finished);
}

// A control callback's answer in Python: a Torques, or an array of joint torques.
Torques torquesOf(const py::object& answer) {
  if (py::isinstance<Torques>(answer)) return answer.cast<Torques>();
  return Torques(answer.cast<JointVector>());
}

void bindRobot(py::module_& m) {
  py::class_<Robot>(m, "Robot", "A drive interface, connected: its lease is this object's.")
      .def(py::init([](const std::string& endpoint, const std::string& name, double timeout_s,
                       const std::string& curve_key_file, const std::string& server_key_file) {
             ConnectOptions o;
             o.name = name;
             o.timeout = std::chrono::milliseconds(static_cast<int64_t>(timeout_s * 1e3));
             o.curve_key_file = curve_key_file;
             o.server_key_file = server_key_file;
             py::gil_scoped_release release;
             return std::make_unique<Robot>(endpoint, o);
           }),
           py::arg("endpoint"), py::arg("name") = "", py::arg("timeout_s") = 1.0,
           py::arg("curve_key_file") = "", py::arg("server_key_file") = "")
      .def_property_readonly("info", &Robot::info, py::return_value_policy::reference_internal)
      .def("read", &Robot::read, py::return_value_policy::copy)
      .def(
          "step",
          [](Robot& r, const JointVector& tau) {
            return waiting(r, [&]() -> const RobotState& { return r.step(Torques(tau)); });
          },
          py::arg("tau_nm"), "send(tau_nm), then receive(): the next state")
      .def(
          "send", [](Robot& r, const JointVector& tau) { r.send(Torques(tau)); }, py::arg("tau_nm"))
      .def("receive",
           [](Robot& r) { return waiting(r, [&]() -> const RobotState& { return r.receive(); }); })
      .def("step_disabled",
           [](Robot& r) {
             return waiting(r, [&]() -> const RobotState& { return r.stepDisabled(); });
           })
      .def("reset_faults", &Robot::resetFaults, py::call_guard<py::gil_scoped_release>())
      .def(
          "control",
          [](Robot& r, const py::function& callback) {
            // The loop without the GIL; the callback takes it for its own turn.
            py::gil_scoped_release release;
            return r.control([&](const RobotState& s, double period_s) {
              py::gil_scoped_acquire acquire;
              return torquesOf(callback(s, period_s));
            });
          },
          py::arg("callback"), "callback(state, period_s) -> tau_nm or Torques(..., finished=True)")
      .def("stop", &Robot::stop)
      .def("__enter__", [](Robot& r) -> Robot& { return r; })
      .def("__exit__", [](Robot& r, const py::args&) { r.stop(); });
}

void bindModel(py::module_& mod) {
  py::class_<Model>(mod, "Model", "The arm's rigid-body model from its URDF (nominal).")
      .def(py::init<const std::string&, const Eigen::Vector3d&>(), py::arg("urdf_path"),
           py::arg("gravity") = Eigen::Vector3d(0.0, 0.0, -9.81))
      .def_property_readonly("dof", &Model::dof)
      .def_property_readonly("joint_names", &Model::jointNames)
      .def(
          "flange_pose",
          [](const Model& m, const JointVector& q) {
            return Eigen::Matrix4d(m.flangePose(q).matrix());
          },
          py::arg("q"))
      .def(
          "jacobian",
          [](const Model& m, const JointVector& q) { return Eigen::MatrixXd(m.jacobian(q)); },
          py::arg("q"))
      .def(
          "mass_matrix",
          [](const Model& m, const JointVector& q) { return Eigen::MatrixXd(m.massMatrix(q)); },
          py::arg("q"))
      .def("bias_forces", &Model::biasForces, py::arg("q"), py::arg("qd"))
      .def("gravity", &Model::gravity, py::arg("q"))
      .def("inverse_dynamics", &Model::inverseDynamics, py::arg("q"), py::arg("qd"), py::arg("qdd"))
      .def_property_readonly("lower_limits", &Model::lowerLimits)
      .def_property_readonly("upper_limits", &Model::upperLimits);
}

}  // namespace

PYBIND11_MODULE(_hil_arm, m) {
  m.doc() = "hil-arm's drive SDK (hil_arm.drive, hil_arm.model)";
  m.attr("PROTOCOL_VERSION") = kProtocolVersion;
  bindErrors(m);
  bindInfo(m);
  bindState(m);
  bindRobot(m);
  bindModel(m);
}
