#include "vn/sim/sim_device.h"

#include <poll.h>
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cstdio>

namespace vn::sim {

using protocol::Result;
using protocol::Status;

namespace {
constexpr double kImuRate = 800.0;

int registerBaud(const RegisterFile& registers, SerialPort port) {
  return static_cast<int>(registers.get(5, port).integer(0));
}
}  // namespace

Result<std::unique_ptr<SimDevice>> SimDevice::create(const SimConfig& config, const SimDeviceOptions& options) {
  auto physics = PhysicsSimulation::create(config, options.data_dir);
  if (!physics) return physics.status();
  std::unique_ptr<SimDevice> device(new SimDevice(config, options, std::move(*physics)));
  if (!options.nvm_path.empty()) {
    auto loaded = device->registers_.load(options.nvm_path);
    if (!loaded) return Status::Error("non-volatile memory: " + loaded.message());
  }
  auto model_options = DeviceModelOptions::fromConfig(config, options.data_dir);
  if (!model_options) return model_options.status();
  device->model_ = std::make_unique<DeviceModel>(*model_options, device->registers_);
  for (SerialPort p : {SerialPort::kOne, SerialPort::kTwo}) {
    Port& port = device->port(p);
    port.path = p == SerialPort::kOne ? options.port_path : options.port2_path;
    if (port.path.empty()) continue;
    if (Status s = device->replug(p); !s) return s;
  }
  device->powerOn();
  return device;
}

SimDevice::SimDevice(const SimConfig& config, const SimDeviceOptions& options, PhysicsSimulation physics)
    : config_(config),
      options_(options),
      physics_(std::make_unique<PhysicsSimulation>(std::move(physics))),
      port_outputs_(std::make_unique<PortOutputs>()),
      clock_(kImuRate, options.speed),
      faults_(config.faults) {
  std::stable_sort(faults_.begin(), faults_.end(),
                   [](const DeviceFault& a, const DeviceFault& b) { return a.start < b.start; });
}

void SimDevice::unplug(SerialPort p) {
  Port& port = this->port(p);
  if (port.link) port.earlier = linkStats(p);
  port.link.reset();
  port.commands.reset();
}

Status SimDevice::replug(SerialPort p) {
  Port& port = this->port(p);
  if (port.path.empty()) return Status::Error("serial port " + std::to_string(static_cast<int>(p)) + " has no path");
  auto pty = PtyPort::open(port.path);
  if (!pty) return pty.status();
  port.link.emplace(std::move(*pty), registerBaud(registers_, p));
  port.link->setHostBuffer(SerialLink::hostBufferFor(options_.speed));
  if (options_.corrupt_rate > 0) port.link->setCorruption(options_.corrupt_rate, options_.corrupt_seed);
  port.commands = std::make_unique<CommandProcessor>(registers_, p, outputs_.get());
  port.commands->setSnapshot(&snapshot_);
  return Status::Ok();
}

void SimDevice::powerOn() {
  // A reset reloads what Write Settings stored, or the factory defaults.
  registers_.restoreFactory();
  if (!options_.nvm_path.empty()) (void)registers_.load(options_.nvm_path);  // checked at create()
  model_->reset(registers_);
  outputs_ = std::make_unique<OutputGenerator>();
  for (SerialPort p : {SerialPort::kOne, SerialPort::kTwo}) {
    Port& port = this->port(p);
    if (!port.link) continue;
    port.link->clearOutput();
    port.link->switchBaudAfterQueued(registerBaud(registers_, p));
    auto restarted = std::make_unique<CommandProcessor>(registers_, p, outputs_.get());
    if (port.commands) restarted->inheritRestartCauses(*port.commands);
    port.commands = std::move(restarted);
    port.commands->setSnapshot(&snapshot_);
  }
  ++resets_;
}

void SimDevice::runFaults(double now) {
  if (restart_at_ >= 0 && now >= restart_at_ - 1e-9) {
    restart_at_ = -1.0;
    powerOn();
    if (boot_error_) raiseError(*boot_error_, now);
    boot_error_.reset();
  }
  // A fault due while the device restarts happens once it runs again.
  while (restart_at_ < 0 && next_fault_ < faults_.size() && faults_[next_fault_].start <= now + 1e-9) {
    const DeviceFault& fault = faults_[next_fault_++];
    if (!faultRestarts(fault.kind)) {
      raiseError(faultErrorCode(fault.kind), now);
      continue;
    }
    // The firmware abandons what it was sending (a message may be cut
    // short: the manual's "discontinuity in the serial output").  A hard
    // fault handler still reports itself; a hung processor cannot, so the
    // watchdog reset is reported by the restarted unit.
    for (auto& port : ports_)
      if (port.link) port.link->clearOutput();
    if (fault.kind == FaultKind::kHardFault) raiseError(faultErrorCode(fault.kind), now);
    else boot_error_ = faultErrorCode(fault.kind);
    restart_at_ = now + kFaultRestartDelay;
  }
}

void SimDevice::raiseError(protocol::ErrorCode code, double now) {
  for (SerialPort p : {SerialPort::kOne, SerialPort::kTwo}) {
    Port& port = this->port(p);
    if (!port.link || !port.commands) continue;
    const Answer answer = port.commands->raiseError(code, answer_buffer_);
    if (!answer.text.empty()) port.link->send(answer.text);
    apply(p, answer.effects, now);
  }
}

void SimDevice::discardHost(SerialPort p) {
  Port& port = this->port(p);
  if (port.link) (void)port.link->receive(io_buffer_);
}

ErrorCounts SimDevice::errorCounts(SerialPort p) const {
  const Port& port = ports_[p == SerialPort::kOne ? 0 : 1];
  return port.commands ? port.commands->errorCounts() : ErrorCounts{};
}

bool SimDevice::step() {
  if (physics_->done()) return false;
  double now = clock_.simTime();
  bool pulled = false;
  for (const TimeWindow& u : options_.unplugs) pulled = pulled || u.contains(now);
  if (pulled != unplugged_) {
    unplugged_ = pulled;
    if (pulled) {
      unplug(SerialPort::kOne);
    } else if (Status s = replug(SerialPort::kOne); !s) {
      std::fprintf(stderr, "vn-sim: replug failed: %s\n", s.message().c_str());
    }
  }
  runFaults(now);
  const bool running = !restarting();
  for (SerialPort p : {SerialPort::kOne, SerialPort::kTwo}) running ? serviceHost(p, now) : discardHost(p);

  // The world moves on while the device restarts; the device model does not.
  const PhysicsSample& sample = physics_->step();
  port_outputs_->clear();
  if (running) {
    model_->step(sample, registers_, snapshot_);
    model_->updateRegisters(snapshot_, registers_);
    outputs_->tick(snapshot_, registers_, *port_outputs_);
  }
  for (SerialPort p : {SerialPort::kOne, SerialPort::kTwo}) {
    Port& port = this->port(p);
    if (!port.link) continue;
    const PortBuffer& out = port_outputs_->port(p);
    if (!out.empty()) port.link->send(out.bytes());
    port.link->flush(now);
  }
  clock_.advance();
  return true;
}

void SimDevice::serviceHost(SerialPort p, double now) {
  Port& port = this->port(p);
  if (!port.link) return;
  std::size_t n = port.link->receive(io_buffer_);
  if (n > 0) port.commands->feed(std::string_view(reinterpret_cast<const char*>(io_buffer_.data()), n));
  while (auto answer = port.commands->next(now, answer_buffer_)) {
    if (!answer->text.empty()) port.link->send(answer->text);
    apply(p, answer->effects, now);
    if (!port.commands) break;  // a reset replaced the processor
  }
}

void SimDevice::apply(SerialPort p, const CommandEffects& effects, double now) {
  if (!effects.any()) return;
  if (effects.baud_change) {
    Port& target = port(effects.baud_change->port);
    if (target.link) target.link->switchBaudAfterQueued(static_cast<int>(effects.baud_change->baud));
  }
  if (effects.async_enabled) outputs_->setPaused(p, !*effects.async_enabled);
  if (effects.binary_poll != 0) {
    auto packet = outputs_->pollBinary(effects.binary_poll, snapshot_, registers_, io_buffer_);
    if (packet) port(p).link->send(std::span(io_buffer_.data(), *packet));
  }
  if (effects.known_magnetic_disturbance) model_->setKnownMagneticDisturbance(*effects.known_magnetic_disturbance);
  if (effects.known_acceleration_disturbance)
    model_->setKnownAccelerationDisturbance(*effects.known_acceleration_disturbance);
  if (effects.set_gyro_bias || effects.set_filter_bias) {
    // Set Gyro Bias copies the gyro estimate into register 74, Set Filter
    // Bias all of them (manual 8.1.3, 9.1.1).
    protocol::RegisterValue startup = registers_.get(74);
    const auto& gyro = model_->nav().gyroBias();
    for (int i = 0; i < 3; ++i) startup.setReal(static_cast<std::size_t>(i), gyro[i]);
    if (effects.set_filter_bias) {
      const auto& accel = model_->nav().accelBias();
      for (int i = 0; i < 3; ++i) startup.setReal(static_cast<std::size_t>(3 + i), accel[i]);
    }
    registers_.set(startup);
  }
  if (effects.write_settings && !options_.nvm_path.empty()) {
    if (Status s = registers_.save(options_.nvm_path); !s) std::fprintf(stderr, "vn-sim: %s\n", s.message().c_str());
  }
  if (effects.restore_factory) {
    registers_.restoreFactory();
    if (!options_.nvm_path.empty()) (void)registers_.save(options_.nvm_path);
  }
  if (effects.reset || effects.restore_factory) {
    // The reply has been queued; let it leave at the old settings first.
    for (SerialPort q : {SerialPort::kOne, SerialPort::kTwo})
      if (port(q).link) port(q).link->flush(now + 1.0);
    powerOn();
  }
}

void SimDevice::waitForNextTick() {
  if (options_.speed == 0) return;
  auto due = clock_.dueTime(clock_.tick());
  auto now = SimClock::Clock::now();
  if (due <= now) return;
  // Sleep until due, but wake for host bytes so answers are not held back a tick.
  std::array<pollfd, 2> fds{};
  nfds_t count = 0;
  for (auto& port : ports_)
    if (port.link) fds[count++] = {port.link->pty().fd(), POLLIN, 0};
  auto wait = std::chrono::duration_cast<std::chrono::nanoseconds>(due - now);
  timespec ts{static_cast<time_t>(wait.count() / 1'000'000'000), static_cast<long>(wait.count() % 1'000'000'000)};
  ::ppoll(fds.data(), count, &ts, nullptr);
}

LinkStats SimDevice::linkStats(SerialPort p) const {
  const Port& port = ports_[p == SerialPort::kOne ? 0 : 1];
  LinkStats total = port.earlier;
  if (port.link) {
    total.bytes_sent += port.link->bytesSent();
    total.bytes_undelivered += port.link->bytesUndelivered();
    total.overruns += port.link->overruns();
    total.bytes_corrupted += port.link->bytesCorrupted();
    total.messages_dropped += port.link->messagesDropped();
    total.host_buffer = port.link->hostBuffer();
    total.host_buffer_peak = std::max(total.host_buffer_peak, port.link->hostBufferPeak());
    const auto& log = port.link->overrunLog();
    total.overrun_log.insert(total.overrun_log.end(), log.begin(), log.end());
  }
  return total;
}

}  // namespace vn::sim
