// vn-sim: a virtual VN-200 on a pseudo-terminal.  Flags, LCM and signals
// only; the device is vn::sim::SimDevice.
#include <CLI/CLI.hpp>
#include <lcm/lcm-cpp.hpp>
#include <spdlog/spdlog.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <optional>
#include <cstdlib>
#include <string>
#include <vector>

#include "vn/protocol/cli_checks.h"
#include "vn/protocol/stderr_log.h"
#include "vn/sim/i2nav_export.h"
#include "vn/sim/sim_device.h"
#include "vn/sim/truth_file.h"
#include "vn/sim/truth_message.h"

namespace {

std::atomic<bool> g_stop{false};
std::atomic<int> g_signal{0};
void onSignal(int signal) {
  g_signal = signal;
  g_stop = true;
}

std::int64_t nowMicros() {
  return std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

// Parses every value of a repeatable flag into `out`; false (logged) at the first bad one.
template <typename Parse, typename T>
bool appendParsed(const char* flag, const std::vector<std::string>& texts, Parse parse, std::vector<T>& out) {
  for (const auto& text : texts) {
    auto parsed = parse(text);
    if (!parsed) {
      spdlog::error("{} {}: {}", flag, text, parsed.message());
      return false;
    }
    out.push_back(*parsed);
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  vn::cli::logToStderr();  // errors and logs apart from the data on stdout
  CLI::App app{
      "vn-sim: a virtual VN-200 GNSS/INS on a pseudo-terminal.\n"
      "Open --port with any serial program (vn-driver, screen, minicom) as you would /dev/ttyUSB0.\n"
      "Publishes the true motion and sensor errors on SIM_TRUTH (--truth-channel; --truth-file also as CSV).\n\n"
      "Exit codes: 0 scenario finished or stopped by SIGINT/SIGTERM; 1 bad flags or configuration;\n"
      "2 cannot create the pty or reach LCM."};
  vn::sim::SimDeviceOptions options;
  std::string config_path, scenario, lcm_url, truth_channel = "SIM_TRUTH", replay_imu, replay_gnss, truth_path,
      stats_path;
  double duration = 0, latitude = 1000, longitude = 1000, height = -1e9, year = 0;
  double wave_height = 0, wave_period = 0;
  long long seed = -1;
  int truth_divisor = 8;
  std::string export_folder;
  int export_rate = 200;
  std::vector<std::string> outages, unplugs, faults;
  options.data_dir = VN_DATA_DIR;

  app.add_option("--port", options.port_path, "Path of the symlink to serial port 1's pty")->capture_default_str();
  app.add_option("--port2", options.port2_path, "Path for serial port 2 (none if not given)");
  app.add_option("--config", config_path, "Simulation YAML (scenario, sensor models; docs/vn-sim-example.yaml)")
      ->check(CLI::ExistingFile);
  app.add_option("--scenario", scenario, "static | drive | flight | ship | calibration | replay (overrides the YAML)")
      ->check(CLI::IsMember({"static", "drive", "flight", "ship", "calibration", "replay"}));
  app.add_option("--replay-imu", replay_imu, "replay: IMU increments file (t dthx dthy dthz [rad] dvx dvy dvz [m/s])");
  app.add_option("--replay-gnss", replay_gnss, "replay: GNSS .pos file (t lat lon h sN sE sD)");
  app.add_option("--duration", duration, "Simulated seconds to run (default: the YAML's, 600)")
      ->check(vn::cli::Positive());
  app.add_option("--lat", latitude, "Start latitude [deg]")->check(CLI::Range(-90.0, 90.0));
  app.add_option("--lon", longitude, "Start longitude [deg]")->check(CLI::Range(-180.0, 180.0));
  app.add_option("--alt", height, "Start height above the WGS-84 ellipsoid [m]");
  app.add_option("--date", year, "Start date as a decimal year, for the WMM (2025.0-2030.0)")
      ->check(CLI::Range(2025.0, 2030.0));
  app.add_option("--seed", seed, "Random seed (same seed, same run)")->check(vn::cli::NonNegative());
  app.add_option("--speed", options.speed, "Speed-up factor: 1 real time, 10 ten times faster, 0 as fast as possible")
      ->capture_default_str()->check(vn::cli::NonNegative());
  app.add_option("--wave-height", wave_height, "ship: significant wave height Hs [m]")->check(vn::cli::Positive());
  app.add_option("--wave-period", wave_period, "ship: peak period Tp [s]")->check(vn::cli::Positive());
  app.add_option("--gnss-outage", outages, "START:DURATION in seconds; repeatable");
  app.add_option("--unplug", unplugs, "START:DURATION in simulated seconds: the cable of port 1 pulled; repeatable");
  app.add_option("--fault", faults,
                 "KIND:START in simulated seconds, repeatable: a device fault of manual 3.7. hard = $VNERR,01 then a "
                 "restart 50 ms later (settings from NVM, as after a reset); watchdog = output stops, the watchdog "
                 "restarts the unit 50 ms later and it sends $VNERR,0A; error-overflow = $VNERR,FF (no restart). "
                 "Added to the YAML's faults list");
  app.add_option("--corrupt", options.corrupt_rate,
                 "Per-byte fault rate of the output lines: each byte flipped, dropped or duplicated with this "
                 "probability each (robustness tests)")
      ->check(CLI::Range(0.0, 0.3));
  app.add_option("--nvm", options.nvm_path, "Non-volatile memory file for Write Settings (none: settings are not kept)")
      ->check(vn::cli::OutputFile());
  app.add_option("--data-dir", options.data_dir, "Folder with wmm/ and egm96/")->capture_default_str();
  app.add_option("--lcm-url", lcm_url, "LCM URL (default: $LCM_DEFAULT_URL or LCM's default)");
  app.add_option("--truth-channel", truth_channel, "Channel for the truth")->capture_default_str();
  app.add_option("--truth-file", truth_path, "Also write the truth as CSV to this file (same rate as SIM_TRUTH)");
  app.add_option("--stats-file", stats_path,
                 "At exit, write serial port 1's line counters to this file (key: value lines): bytes sent, "
                 "bytes the host never read because its buffers overflowed (bytes_undelivered, overruns, and an "
                 "'overrun: START_S BYTES' line each), corrupted bytes, dropped messages")
      ->check(vn::cli::OutputFile());
  app.add_option("--truth-divisor", truth_divisor, "Publish SIM_TRUTH every N IMU ticks (800/N Hz)")
      ->capture_default_str()->check(CLI::Range(1, 800));
  app.add_option("--export-i2nav", export_folder,
                 "No device: run the scenario as fast as possible and write FOLDER/imu.txt (increments), "
                 "FOLDER/gnss.pos (positions only) and FOLDER/truth.nav (the true state) in the i2Nav/KF-GINS "
                 "text formats, for vn-estimator --imu/--gnss or another filter; then exit.  Written as they are "
                 "simulated, each as FILE.partial, all three renamed at the end: a failure or Ctrl-C leaves the "
                 "folder as it was")
      ->check(CLI::ExistingDirectory);
  app.add_option("--export-rate", export_rate, "--export-i2nav: IMU records per second, 800 / N (800, 400, 200, ...)")
      ->capture_default_str()
      ->check(CLI::Validator(
          [](std::string& v) {
            const int hz = std::atoi(v.c_str());
            return hz > 0 && 800 % hz == 0 ? std::string{}
                                           : v + " does not divide 800 Hz; give 800, 400, 200, 160, 100, ...";
          },
          "800/N"));
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 1;  // --help is 0; every flag error is 1, as documented
  }

  auto config = config_path.empty() ? vn::sim::simConfigFromYamlText("{}") : vn::sim::loadSimConfig(config_path);
  if (!config) {
    spdlog::error("{}", config.message());
    return 1;
  }
  if (!scenario.empty()) config->scenario = scenario;
  if (!replay_imu.empty()) config->replay_imu_path = replay_imu;
  if (!replay_gnss.empty()) config->replay_gnss_path = replay_gnss;
  if (config->scenario == "replay" && (config->replay_imu_path.empty() || config->replay_gnss_path.empty())) {
    spdlog::error("the replay scenario needs --replay-imu FILE and --replay-gnss FILE (or scenario: replay: "
                  "{imu: FILE, gnss: FILE} in the --config YAML)");
    return 1;
  }
  if (duration > 0) config->scenario_options.duration = duration;
  if (latitude < 999) config->scenario_options.latitude_deg = latitude;
  if (longitude < 999) config->scenario_options.longitude_deg = longitude;
  if (height > -1e8) config->scenario_options.height = height;
  if (year > 0) config->scenario_options.decimal_year = year;
  if (seed >= 0) config->scenario_options.seed = static_cast<std::uint64_t>(seed);
  if (wave_height > 0) config->ship.significant_wave_height = wave_height;
  if (wave_period > 0) config->ship.peak_period = wave_period;
  if (!appendParsed("--gnss-outage", outages, vn::sim::parseTimeWindow, config->gnss.outages) ||
      !appendParsed("--unplug", unplugs, vn::sim::parseTimeWindow, options.unplugs) ||
      !appendParsed("--fault", faults, vn::sim::parseDeviceFault, config->faults))
    return 1;

  if (!export_folder.empty()) {
    vn::sim::I2navExportOptions export_options;
    export_options.imu_divisor = 800 / export_rate;
    vn::sim::scenarioGpsStart(*config, export_options.gps_week, export_options.tow_at_start);
    // Ctrl-C ends the export through the library, whose writer then removes
    // its three partial files; the exit status stays "killed by the signal".
    std::signal(SIGINT, onSignal);
    std::signal(SIGTERM, onSignal);
    auto counts = vn::sim::exportI2navFiles(*config, options.data_dir, export_options, export_folder, &g_stop);
    if (!counts) {
      spdlog::error("--export-i2nav {}: {}", export_folder, counts.message());
      if (const int signal = g_signal.load(); signal != 0) {
        std::signal(signal, SIG_DFL);
        std::raise(signal);
      }
      return 1;
    }
    spdlog::info("vn-sim: {} scenario, {:.0f} s: {} IMU records at {} Hz, {} GNSS positions, {} truth records in {}",
                 config->scenario, config->scenario_options.duration, counts->imu, export_rate, counts->gnss,
                 counts->truth, export_folder);
    return 0;
  }
  if (seed >= 0) options.corrupt_seed = static_cast<std::uint64_t>(seed) + 1;
  lcm::LCM lcm(lcm_url);
  if (!lcm.good()) {
    spdlog::error("cannot open LCM{}: {}", lcm_url.empty() ? "" : " at " + lcm_url, vn::cli::kLcmUrlHint);
    return 2;
  }
  auto device = vn::sim::SimDevice::create(*config, options);
  if (!device) {
    spdlog::error("{}", device.message());
    return device.message().find("pty") != std::string::npos ? 2 : 1;
  }
  std::optional<vn::sim::TruthFile> truth_file;
  if (!truth_path.empty()) {
    auto file = vn::sim::TruthFile::create(truth_path);
    if (!file) {
      spdlog::error("{}", file.message());
      return 1;
    }
    truth_file = std::move(*file);
  }
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  spdlog::info("vn-sim: {} scenario on {}{}, speed {}x", config->scenario, options.port_path,
               options.port2_path.empty() ? "" : " and " + options.port2_path, options.speed);

  vn::sim_truth_t truth_msg;
  vn::sim::SimTruthRecord record;
  std::int64_t tick = 0;
  while (!g_stop && (*device)->step()) {
    if (tick++ % truth_divisor == 0) {
      const auto& sim = (*device)->physics();
      sim.fillTruth(record);
      const auto& time = (*device)->snapshot().out.time;
      vn::sim::toMessage(record, *config, nowMicros(), static_cast<std::int64_t>(time.startup_ns),
                         static_cast<std::int64_t>(time.gps_ns), truth_msg);
      lcm.publish(truth_channel, &truth_msg);
      if (truth_file) {
        if (auto written = truth_file->write(record, static_cast<std::int64_t>(time.startup_ns)); !written) {
          spdlog::error("{}", written.message());
          return 1;
        }
      }
    }
    (*device)->waitForNextTick();
  }
  if (truth_file) {
    if (auto closed = truth_file->close(); !closed) {
      spdlog::error("{}", closed.message());
      return 1;
    }
  }
  spdlog::info("vn-sim: stopped at {:.1f} s simulated", (*device)->simTime());
  const vn::sim::LinkStats line = (*device)->linkStats(vn::sim::SerialPort::kOne);
  if (line.bytes_undelivered > 0)
    spdlog::warn("vn-sim: port 1: {} of {} bytes sent never reached the host ({} overruns: it did not read for "
                 "longer than its {} byte buffer lasts)",
                 line.bytes_undelivered, line.bytes_sent, line.overruns, line.host_buffer);
  if (!stats_path.empty()) {
    std::FILE* f = std::fopen(stats_path.c_str(), "w");
    if (f == nullptr) {
      spdlog::error("--stats-file {}: cannot write it", stats_path);
      return 1;
    }
    std::fprintf(f,
                 "sim_time_s: %.3f\nbytes_sent: %llu\nbytes_undelivered: %llu\noverruns: %llu\n"
                 "bytes_corrupted: %llu\nmessages_dropped: %llu\nhost_buffer: %zu\nhost_buffer_peak: %zu\n",
                 (*device)->simTime(), static_cast<unsigned long long>(line.bytes_sent),
                 static_cast<unsigned long long>(line.bytes_undelivered),
                 static_cast<unsigned long long>(line.overruns), static_cast<unsigned long long>(line.bytes_corrupted),
                 static_cast<unsigned long long>(line.messages_dropped), line.host_buffer, line.host_buffer_peak);
    // One line per overrun: when it began [s simulated] and the bytes it lost.
    for (const auto& o : line.overrun_log)
      std::fprintf(f, "overrun: %.4f %llu\n", o.start_s, static_cast<unsigned long long>(o.bytes));
    if (std::fclose(f) != 0) {
      spdlog::error("--stats-file {}: cannot write it", stats_path);
      return 1;
    }
  }
  return 0;
}
