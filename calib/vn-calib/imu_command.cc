// `vn-calib imu`: reads a multi-position recording (an LCM log of VN200_IMU,
// or two imu_tk text files), runs the library's accelerometer and gyro
// calibration, prints the result and verdicts, writes the result file and,
// on request, gnuplot pictures of the per-interval errors.
#include "imu_command.h"

#include <lcm/lcm-cpp.hpp>
#include <spawn.h>
#include <sys/wait.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "vn/calib/calibration_message.h"
#include "vn/protocol/cli_checks.h"
#include "vn/calib/imu_calibration.h"
#include "vn/calib/imu_log.h"
#include "vn/calib/register_client.h"
#include "vn/calib/scale_misalignment.h"
#include "vn/calib/text_samples.h"
#include "vn/calibration_t.hpp"

extern char** environ;

namespace vn::calib_app {
namespace {

using vn::calib::Result;
using vn::calib::Status;

// Exit codes, as --help documents them.
constexpr int kExitOk = 0;
constexpr int kExitInput = 1;   // bad flags, unreadable input, or the fit could not be made
constexpr int kExitReject = 2;  // a result was written, but a verdict is reject
constexpr int kExitRefused = 3; // --apply refused: a verdict is not accept (no --force); nothing sent
constexpr int kExitApply = 4;   // --apply failed: no driver, refused by it, device error, read-back mismatch

constexpr double kDeg = 180.0 / std::numbers::pi;

struct ImuArgs {
  std::string log, prefix = "VN200", accel, gyro, out, plots;
  double gravity = 9.80665;
  double threshold = 0.0;  // 0 = scan
  double initial_static = 50.0;
  double window = 1.0;
  double min_interval = 1.0;
  bool bias_all = false;
  bool publish = false;
  std::string lcm_url, channel = "CALIBRATION", output_prefix;
  bool apply = false, save = false, force = false, recorded_with_factory = false, recorded_with_current = false;
  // Text input only: the nominal conversion of the raw numbers, the "before" reference.
  double accel_scale = 1.0, accel_offset = 0.0, gyro_scale = 1.0, gyro_offset = 0.0;
};

Status readInput(const ImuArgs& a, vn::calib::Vector3Series& accel, vn::calib::Vector3Series& gyro) {
  if (!a.log.empty()) {
    auto records = vn::calib::readImuLog(a.log, a.prefix + "_IMU");
    if (!records) return records.status();
    for (const auto& r : *records) {
      if (r.has_accel) accel.push_back(r.time, r.accel);
      if (r.has_gyro) gyro.push_back(r.time, r.gyro);
    }
    if (accel.empty() || gyro.empty()) {
      return Status::Error(a.log + ": the " + a.prefix + "_IMU messages carry no uncompensated " +
                           (accel.empty() ? "accelerometer" : "gyro") +
                           " field; configure the driver's output with UncompAccel and UncompGyro");
    }
    return Status::Ok();
  }
  auto acc = vn::calib::readTextSamples(a.accel);
  if (!acc) return acc.status();
  auto gyr = vn::calib::readTextSamples(a.gyro);
  if (!gyr) return gyr.status();
  accel = std::move(*acc);
  gyro = std::move(*gyr);
  return Status::Ok();
}

void printMatrix(const char* name, const Eigen::Matrix3d& m) {
  for (int i = 0; i < 3; ++i) {
    std::printf("  %s%s [% .9g, % .9g, % .9g]\n", i == 0 ? name : " ", i == 0 ? ":" : " ", m(i, 0), m(i, 1), m(i, 2));
  }
}

void printResult(const char* title, const vn::calib::CompensationResult& r, const char* residual_unit,
                 double residual_factor) {
  const auto d = vn::calib::decomposeScaleMisalignment(r.C);
  std::printf("%s (register %d)\n", title, vn::calib::compensationRegister(r.kind));
  printMatrix("C", r.C);
  std::printf("  B: [%.9g, %.9g, %.9g]\n", r.B(0), r.B(1), r.B(2));
  std::printf("  scale (diag C): [%.9g, %.9g, %.9g]\n", d.scale(0), d.scale(1), d.scale(2));
  // T = C K^-1: T(i, j) is how far sensor axis i leans towards axis j.
  std::printf("  misalignment T(i,j) [deg]: 01 %.4f  02 %.4f  10 %.4f  12 %.4f  20 %.4f  21 %.4f\n",
              d.misalignment_deg(0, 1), d.misalignment_deg(0, 2), d.misalignment_deg(1, 0), d.misalignment_deg(1, 2),
              d.misalignment_deg(2, 0), d.misalignment_deg(2, 1));
  std::printf("  residual RMS before %.6g %s (max %.6g), after %.6g %s (max %.6g); condition number %.3g\n",
              r.residual_rms_before * residual_factor, residual_unit, r.residual_max_before * residual_factor,
              r.residual_rms_after * residual_factor, residual_unit, r.residual_max_after * residual_factor,
              r.condition_number);
  std::printf("  verdict: %s (%s)\n", vn::calib::verdictName(r.verdict), r.reason.c_str());
}

// Runs gnuplot on `script`; the data files stay for another tool when it is missing.
Status runGnuplot(const std::string& script) {
  std::string program = "gnuplot";
  std::string arg = script;
  char* argv[] = {program.data(), arg.data(), nullptr};
  pid_t pid = 0;
  if (posix_spawnp(&pid, "gnuplot", nullptr, nullptr, argv, environ) != 0) {
    return Status::Error("cannot run gnuplot (apt install gnuplot-nox); the data and script are in place: " + script);
  }
  int status = 0;
  if (waitpid(pid, &status, 0) != pid || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    return Status::Error("gnuplot failed on " + script);
  }
  return Status::Ok();
}

// Bars per interval: before on top, after below (they differ by orders of magnitude).
Status writePlot(const std::string& dir, const std::string& name, const std::string& title, const std::string& xlabel,
                 const std::string& unit,
                 const std::vector<double>& before, const std::vector<double>& after, double factor) {
  const std::string data = dir + "/" + name + ".dat", script = dir + "/" + name + ".gp";
  {
    std::ofstream f(data);
    if (!f) return Status::Error("cannot write " + data);
    f << "# index before after [" << unit << "]\n";
    for (std::size_t i = 0; i < after.size(); ++i) f << i << " " << before[i] * factor << " " << after[i] * factor << "\n";
  }
  {
    std::ofstream f(script);
    if (!f) return Status::Error("cannot write " + script);
    f << "set terminal pngcairo size 1000,700\n"
      << "set output '" << dir << "/" << name << ".png'\n"
      << "set multiplot layout 2,1 title '" << title << "'\n"
      << "set style fill solid 0.6\nset boxwidth 0.8\nset grid ytics\nset xlabel '" << xlabel << "'\n"
      << "set xrange [-1:" << after.size() << "]\n"
      << "set ylabel 'before [" << unit << "]'\n"
      << "plot '" << data << "' using 1:2 with boxes lc rgb '#c04040' title 'before'\n"
      << "set ylabel 'after [" << unit << "]'\n"
      << "plot '" << data << "' using 1:3 with boxes lc rgb '#4060c0' title 'after'\n"
      << "unset multiplot\n";
  }
  return runGnuplot(script);
}

vn::calibration_t toMessage(const vn::calib::CompensationResult& r, const vn::calib::Vector3Series& samples,
                            const std::string& source) {
  return vn::calib::toCalibrationMessage(
      r, static_cast<int64_t>(std::llround(samples.time.front() * 1e9)),
      static_cast<int64_t>(std::llround(samples.time.back() * 1e9)), source,
      std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::system_clock::now().time_since_epoch()).count());
}

// Registers 25 and 84 through vn-driver's register service: both verdicts
// are checked before anything is sent, each register is composed
// (register_value.h), written and read back, and Write Settings follows
// once, only with --save.
int apply(const ImuArgs& a, const vn::calib::CompensationResult& accel, const vn::calib::CompensationResult& gyro) {
  for (const auto* r : {&accel, &gyro}) {
    if (r->verdict != vn::calib::Verdict::kAccept && !a.force) {
      std::fprintf(stderr, "vn-calib imu: --apply refused: the %s verdict is %s (%s); nothing sent (--force applies "
                   "it anyway)\n", vn::calib::sensorKey(r->kind), vn::calib::verdictName(r->verdict), r->reason.c_str());
      return kExitRefused;
    }
  }
  lcm::LCM lcm(a.lcm_url);
  if (!lcm.good()) {
    std::fprintf(stderr, "vn-calib imu: --apply: cannot open LCM (%s): %s\n", a.lcm_url.empty() ? "default URL" : a.lcm_url.c_str(),
                 vn::cli::kLcmUrlHint);
    return kExitApply;
  }
  vn::calib::RegisterClientOptions ro;
  ro.prefix = a.prefix;
  vn::calib::RegisterClient client(lcm, ro);
  vn::calib::ApplyOptions ao;
  ao.force = a.force;
  ao.recorded_with_current = a.recorded_with_current;
  for (const auto* r : {&accel, &gyro}) {
    auto applied = vn::calib::applyCompensation(client, *r, ao);
    if (!applied) {
      std::fprintf(stderr, "vn-calib imu: --apply %s: %s\n", vn::calib::sensorKey(r->kind), applied.message().c_str());
      return kExitApply;
    }
    std::printf("register %d written and read back:", vn::calib::compensationRegister(r->kind));
    for (const auto& v : applied->values) std::printf(" %s", v.c_str());
    std::printf("\n");
  }
  if (a.save) {
    if (vn::calib::Status s = client.writeSettings(); !s) {
      std::fprintf(stderr, "vn-calib imu: --apply --save: %s\n", s.message().c_str());
      return kExitApply;
    }
    std::printf("saved to non-volatile memory (Write Settings)\n");
  } else {
    std::printf("not saved: lost at the next reset (use --save to keep it)\n");
  }
  return kExitOk;
}

int run(const ImuArgs& a) {
  if (auto bad = vn::cli::outputFileProblem(a.out); !bad.empty()) {  // before reading and solving
    std::fprintf(stderr, "vn-calib imu: --out: %s\n", bad.c_str());
    return kExitInput;
  }
  if (auto replaceable = vn::calib::replaceableCalibrationFile(a.out); !replaceable) {  // never overwritten
    std::fprintf(stderr, "vn-calib imu: --out: %s\n", replaceable.message().c_str());
    return kExitInput;
  }
  vn::calib::Vector3Series accel, gyro;
  if (Status s = readInput(a, accel, gyro); !s) {
    std::fprintf(stderr, "vn-calib imu: %s\n", s.message().c_str());
    return kExitInput;
  }
  vn::calib::ImuCalibrationOptions o;
  o.detector.initial_static_duration = a.initial_static;
  o.detector.window_duration = a.window;
  o.detector.min_interval_duration = a.min_interval;
  if (a.threshold > 0.0) o.threshold_multiples = {a.threshold};
  o.accel.gravity = a.gravity;
  o.gyro.bias_source = a.bias_all ? vn::calib::GyroCalibrationOptions::BiasSource::kAllIntervals
                                  : vn::calib::GyroCalibrationOptions::BiasSource::kInitialInterval;
  if (a.log.empty()) {
    o.accel.before_C = Eigen::Matrix3d::Identity() * a.accel_scale;
    o.accel.before_B = Eigen::Vector3d::Constant(a.accel_offset);
    o.gyro.before_C = Eigen::Matrix3d::Identity() * a.gyro_scale;
    o.gyro.before_B = Eigen::Vector3d::Constant(a.gyro_offset);
  } else {
    o.gyro.initial_scale = 1.0;  // device data is in rad/s
  }
  auto c = vn::calib::calibrateImu(accel, gyro, o);
  if (!c) {
    std::fprintf(stderr, "vn-calib imu: %s\n", c.message().c_str());
    return kExitInput;
  }
  std::printf("%zu accelerometer and %zu gyro samples; %zu static intervals (threshold %.3g x the initial variance)\n",
              accel.size(), gyro.size(), c->intervals.size(), c->threshold_multiple);
  printResult("accelerometer", c->accel.result, "m/s^2", 1.0);
  printResult("gyro", c->gyro.result, "deg", kDeg);

  // Keep what another solve (mag) wrote in the same file, read again now.
  auto existing = vn::calib::replaceableCalibrationFile(a.out);
  if (!existing) {
    std::fprintf(stderr, "vn-calib imu: --out: %s\n", existing.message().c_str());
    return kExitInput;
  }
  vn::calib::CalibrationFile file = std::move(*existing);
  // UncompAccel/UncompGyro carry register 26 but not 25/84: the fits are
  // relative to register 26 only (register_value.h).
  if (a.recorded_with_factory) {
    c->accel.result.recorded_with = vn::calib::RecordingRegisters{};
    c->gyro.result.recorded_with = vn::calib::RecordingRegisters{};
  }
  file.accel = c->accel.result;
  file.gyro = c->gyro.result;
  if (Status s = vn::calib::writeCalibrationFile(a.out, file); !s) {
    std::fprintf(stderr, "vn-calib imu: %s\n", s.message().c_str());
    return kExitInput;
  }
  std::printf("wrote %s\n", a.out.c_str());

  const std::string channel = a.output_prefix.empty() ? a.channel : a.output_prefix + "_CALIBRATION";
  if (a.publish) {
    lcm::LCM lcm(a.lcm_url);
    if (!lcm.good()) {
      std::fprintf(stderr, "vn-calib imu: cannot open LCM (%s): %s\n", a.lcm_url.empty() ? "default URL" : a.lcm_url.c_str(),
                   vn::cli::kLcmUrlHint);
      return kExitInput;
    }
    const std::string source = a.log.empty() ? a.accel : a.log;
    const vn::calibration_t acc = toMessage(c->accel.result, accel, source);
    const vn::calibration_t gyr = toMessage(c->gyro.result, gyro, source);
    if (lcm.publish(channel, &acc) != 0 || lcm.publish(channel, &gyr) != 0) {
      std::fprintf(stderr, "vn-calib imu: publishing on %s failed\n", channel.c_str());
      return kExitInput;
    }
    std::printf("published accel and gyro on %s\n", channel.c_str());
  }

  if (!a.plots.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(a.plots, ec);
    Status s = writePlot(a.plots, "accel_norm_error", "static-interval accelerometer norm error |X| - g", "static interval",
                         "m/s^2",
                         c->accel.norm_error_before, c->accel.norm_error_after, 1.0);
    if (s) {
      s = writePlot(a.plots, "gyro_rotation_error", "gyro rotation-matching error per movement", "movement", "deg",
                    c->gyro.rotation_error_before, c->gyro.rotation_error_after, kDeg);
    }
    if (!s) {
      std::fprintf(stderr, "vn-calib imu: plots: %s\n", s.message().c_str());
      return kExitInput;
    }
    std::printf("plots in %s (accel_norm_error.png, gyro_rotation_error.png)\n", a.plots.c_str());
  }
  const bool rejected = c->accel.result.verdict == vn::calib::Verdict::kReject ||
                        c->gyro.result.verdict == vn::calib::Verdict::kReject;
  if (a.apply) {
    if (int code = apply(a, c->accel.result, c->gyro.result); code != kExitOk) return code;
  }
  return rejected ? kExitReject : kExitOk;
}

}  // namespace

void addImuCommand(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<ImuArgs>();
  CLI::App* cmd = app.add_subcommand(
      "imu", "Accelerometer (register 25) and gyro (register 84) compensation X = C (raw - B) from a multi-position "
             "recording: a long initial rest, then many static orientations joined by hand movements "
             "(Tedaldi, Pretto, Menegatti, ICRA 2014)");
  auto* log = cmd->add_option("--log", args->log, "LCM log with <prefix>_IMU messages carrying the uncompensated accel and gyro")
                  ->check(CLI::ExistingFile);
  cmd->add_option("--prefix", args->prefix, "channel prefix of the log's IMU channel")->capture_default_str();
  auto* accel = cmd->add_option("--accel", args->accel, "accelerometer text file, 'time x y z' per line, any units")
                    ->check(CLI::ExistingFile);
  auto* gyro = cmd->add_option("--gyro", args->gyro, "gyro text file, 'time x y z' per line, same time base")
                   ->check(CLI::ExistingFile);
  log->excludes(accel)->excludes(gyro);
  accel->needs(gyro);
  gyro->needs(accel);
  cmd->add_option("--gravity", args->gravity, "local gravity the static accelerometer norm is fitted to [m/s^2]")
      ->capture_default_str()
      ->check(vn::cli::Positive());
  cmd->add_option("--out", args->out, "result YAML (accel and gyro keys; a mag result already in it is kept)")->required();
  cmd->add_option("--plots", args->plots, "folder for gnuplot PNGs of the per-interval errors before/after");
  cmd->add_option("--threshold-multiple", args->threshold,
                  "static threshold as a multiple of the initial variance; default: scan 2..10 and keep the best fit")
      ->check(vn::cli::Positive());
  cmd->add_option("--initial-static", args->initial_static, "length of the initial rest [s]")
      ->capture_default_str()
      ->check(vn::cli::Positive());
  cmd->add_option("--window", args->window, "static detector's variance window [s]")
      ->capture_default_str()
      ->check(vn::cli::Positive());
  cmd->add_option("--min-interval", args->min_interval, "shortest static interval used [s]")
      ->capture_default_str()
      ->check(vn::cli::NonNegative());
  cmd->add_flag("--publish", args->publish, "also publish both results as vn.calibration_t on --channel");
  auto* channel = cmd->add_option("--channel", args->channel, "channel for --publish")->capture_default_str();
  cmd->add_option("--output-prefix", args->output_prefix,
                  "publish on <output-prefix>_CALIBRATION instead of CALIBRATION (a second device)")
      ->excludes(channel);
  auto* apply = cmd->add_flag("--apply", args->apply,
                              "write registers 25 and 84 through vn-driver's register service (--prefix; vn-driver "
                              "--allow-writes), read each back; refuses a verdict other than accept");
  cmd->add_flag("--save", args->save, "with --apply: also Write Settings (non-volatile)")->needs(apply);
  cmd->add_flag("--force", args->force, "with --apply: apply a verdict other than accept")->needs(apply);
  cmd->add_flag("--recorded-with-factory", args->recorded_with_factory,
                "declare that register 26 was identity while recording (stored as recorded_with; UncompAccel/"
                "UncompGyro do not carry registers 25/84)");
  cmd->add_flag("--recorded-with-current", args->recorded_with_current,
                "with --apply, when the recording registers are unknown: compose with register 26 as the device "
                "holds it now")->needs(apply);
  cmd->add_option("--lcm-url", args->lcm_url, "LCM URL for --publish (default: $LCM_DEFAULT_URL or LCM's default)");
  cmd->add_flag("--bias-all-intervals", args->bias_all,
                "gyro bias from every static interval instead of the initial rest");
  cmd->add_option("--accel-nominal-scale", args->accel_scale,
                  "text input: nominal accel scale (units per count), the 'before' reference")->capture_default_str();
  cmd->add_option("--accel-nominal-offset", args->accel_offset,
                  "text input: nominal accel offset (counts), the 'before' reference")->capture_default_str();
  cmd->add_option("--gyro-nominal-scale", args->gyro_scale,
                  "text input: nominal gyro scale (rad/s per count), the 'before' reference")->capture_default_str();
  cmd->add_option("--gyro-nominal-offset", args->gyro_offset,
                  "text input: nominal gyro offset (counts), the 'before' reference")->capture_default_str();
  cmd->footer(
      "Input: --log FILE.lcm, or --accel and --gyro text files.  C and B are in the input's units (m/s^2 and rad/s "
      "for device logs).  The gyro is aligned to the calibrated accelerometer frame.\n"
      "Exit codes: 0 result written (verdicts accept or marginal) and applied if asked, 1 bad flags, input or "
      "failed fit, 2 result written but a verdict is reject, 3 --apply refused (a verdict is not accept), "
      "4 --apply failed.");
  cmd->callback([args, cmd, &exit_code]() {
    if (args->log.empty() && args->accel.empty()) {
      std::fprintf(stderr, "vn-calib imu: give --log FILE.lcm, or --accel FILE.txt and --gyro FILE.txt\n%s",
                   cmd->help().c_str());
      exit_code = kExitInput;
      return;
    }
    exit_code = run(*args);
  });
}

}  // namespace vn::calib_app
