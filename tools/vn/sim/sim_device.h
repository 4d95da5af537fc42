// The virtual VN-200: physics, the device's IMU/navigation model, its
// registers and non-volatile memory, its command processors and outputs,
// and its serial ports on pseudo-terminals, driven by one IMU tick at a time.
//
//   auto device = SimDevice::create(config, options);
//   while (!stop && device->step()) device->waitForNextTick();
#pragma once

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "vn/protocol/status.h"
#include "vn/sim/command_processor.h"
#include "vn/sim/device_fault.h"
#include "vn/sim/device_model.h"
#include "vn/sim/output_generator.h"
#include "vn/sim/time_window.h"
#include "vn/sim/physics.h"
#include "vn/sim/register_file.h"
#include "vn/sim/serial_link.h"
#include "vn/sim/sim_clock.h"
#include "vn/sim/sim_config.h"

namespace vn::sim {

struct SimDeviceOptions {
  std::string port_path = "/tmp/vn200";  // serial port 1 (a symlink to the pty)
  std::string port2_path;                // serial port 2; empty = not connected
  // Non-volatile memory file for Write Settings; empty = settings are lost
  // when the process ends (as on a unit that was never saved).
  std::string nvm_path;
  std::string data_dir;   // holds wmm/ and egm96/
  double speed = 1.0;     // 1 real time, 10 ten times faster, 0 as fast as possible
  // Robustness tests: the cable pulled at `start` s for `duration` s (port 1),
  // and a per-byte fault rate on every port's output (flip, drop, duplicate).
  std::vector<TimeWindow> unplugs;  // port 1's cable pulled (--unplug start:duration)
  double corrupt_rate = 0.0;
  std::uint64_t corrupt_seed = 1;
};

// What one serial port's line did since start, over every plug-in.
struct LinkStats {
  std::uint64_t bytes_sent = 0;         // left the device at the line rate
  std::uint64_t bytes_undelivered = 0;  // overflowed the host's buffers: never read by the host
  std::uint64_t overruns = 0;           // runs of undelivered bytes
  std::uint64_t bytes_corrupted = 0;    // --corrupt faults (flips, drops, duplicates)
  std::uint64_t messages_dropped = 0;   // device output buffer overflow (outputs above the baud)
  std::size_t host_buffer = 0;          // host buffer behind the pty [bytes]
  std::size_t host_buffer_peak = 0;     // most of it ever used [bytes]
  std::vector<SerialLink::Overrun> overrun_log;  // when each overrun began [s simulated], bytes lost
};

class SimDevice {
 public:
  static protocol::Result<std::unique_ptr<SimDevice>> create(const SimConfig& config, const SimDeviceOptions& options);

  // One IMU tick (1/800 s of simulated time): host input answered, physics
  // and device model advanced, outputs queued, serial lines flushed.
  // Returns false once the scenario has ended.
  bool step();
  // Sleeps (watching the ptys) until the next tick is due.
  void waitForNextTick();

  double simTime() const { return clock_.simTime(); }
  const DeviceSnapshot& snapshot() const { return snapshot_; }
  const RegisterFile& registers() const { return registers_; }
  const PhysicsSimulation& physics() const { return *physics_; }
  // Power-ons so far: start-up, every reset, restore and fault restart.
  std::uint64_t resets() const { return resets_; }
  LinkStats linkStats(SerialPort port) const;
  // A port's error counters as its `system errors` screen shows them; all 0
  // for a port that is not connected.
  ErrorCounts errorCounts(SerialPort port) const;
  // Between a hard fault or watchdog reset and the restart
  // (config.faults, device_fault.h): nothing runs, nothing is sent.
  bool restarting() const { return restart_at_ >= 0; }

  // The cable: unplug() removes the pty and its link (as /dev/ttyUSB0
  // vanishes), replug() creates a new one at the same path.
  void unplug(SerialPort port);
  protocol::Status replug(SerialPort port);

 private:
  SimDevice(const SimConfig& config, const SimDeviceOptions& options, PhysicsSimulation physics);
  struct Port {
    std::optional<SerialLink> link;
    std::unique_ptr<CommandProcessor> commands;
    std::string path;
    LinkStats earlier;  // of links unplugged before the current one
  };
  Port& port(SerialPort p) { return ports_[p == SerialPort::kOne ? 0 : 1]; }
  void serviceHost(SerialPort p, double now);
  void apply(SerialPort p, const CommandEffects& effects, double now);
  void powerOn();  // reset: registers from NVM, model and outputs re-initialised
  // Starts the faults due at `now` and restarts the device when one is over.
  void runFaults(double now);
  // Sends a device-raised error on every connected port.
  void raiseError(protocol::ErrorCode code, double now);
  // What the host sent while the processor was not running: lost.
  void discardHost(SerialPort p);

  SimConfig config_;
  SimDeviceOptions options_;
  std::unique_ptr<PhysicsSimulation> physics_;
  RegisterFile registers_;
  std::unique_ptr<DeviceModel> model_;
  std::unique_ptr<OutputGenerator> outputs_;
  std::unique_ptr<PortOutputs> port_outputs_;
  DeviceSnapshot snapshot_;
  SimClock clock_;
  std::array<Port, 2> ports_;
  std::array<char, 8192> answer_buffer_{};
  std::array<std::uint8_t, 16384> io_buffer_{};
  std::uint64_t resets_ = 0;
  bool unplugged_ = false;
  std::vector<DeviceFault> faults_;  // config.faults by start time
  std::size_t next_fault_ = 0;
  double restart_at_ = -1.0;         // >= 0 while a fault's restart is pending
  std::optional<protocol::ErrorCode> boot_error_;  // reported by the restarted unit (watchdog)
};

}  // namespace vn::sim
