#include "mag_command.h"

#include <lcm/lcm-cpp.hpp>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <ctime>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "vn/calib/calibration_message.h"
#include "vn/protocol/cli_checks.h"
#include "vn/calib/calibration_plots.h"
#include "vn/calib/calibration_result.h"
#include "vn/calib/ellipsoid_fit.h"
#include "vn/calib/imu_log.h"
#include "vn/calib/mag_calibration.h"
#include "vn/calib/mag_online.h"
#include "vn/calib/register_client.h"
#include "vn/calib/text_samples.h"
#include "vn/calibration_t.hpp"
#include "vn/imu_t.hpp"
#include "vn/nav/wmm.h"

namespace vn::calib_app {
namespace {

using namespace vn::calib;
constexpr double kDeg = 0.017453292519943295;

std::atomic<bool> g_stop{false};
void onSignal(int) { g_stop = true; }

std::int64_t nowMicros() {
  return std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

struct MagArgs {
  bool live = false;
  std::string log, input;
  double field_strength = 0.0;
  double lat = 1000.0, lon = 1000.0, alt = 0.0;
  std::string date;
  std::string out, plots, prefix = "VN200", lcm_url, data_dir = VN_DATA_DIR, loss = "huber", output_prefix;
  bool apply = false, save = false, force = false, continuous = false, align = false;
  bool recorded_with_factory = false, recorded_with_current = false;
  int samples_per_block = 8;
  double duration = 120.0, loss_scale = 0.01, convergence = 0.5;
  int min_samples = 200;
};

struct Samples {
  std::vector<Eigen::Vector3d> mag, accel;  // accel empty unless --align-to-accel
  std::int64_t first_ns = 0, last_ns = 0;
  std::string source;
};

// "2026.95" or "2026-12-14"; empty: today (UTC).
Result<double> parseDate(const std::string& text) {
  if (text.empty()) {
    const std::time_t t = std::time(nullptr);
    std::tm tm{};
    gmtime_r(&t, &tm);
    return vn::nav::decimalYear(tm.tm_year + 1900, tm.tm_mon + 1, tm.tm_mday,
                                tm.tm_hour * 3600.0 + tm.tm_min * 60.0 + tm.tm_sec);
  }
  int y = 0, m = 0, d = 0, used = 0;
  char c1 = 0, c2 = 0;
  // %n: the whole text must be the date ("2026-12-14x" is refused, not read as the 14th).
  if (std::sscanf(text.c_str(), "%d%c%d%c%d%n", &y, &c1, &m, &c2, &d, &used) == 5 && c1 == '-' && c2 == '-' &&
      static_cast<std::size_t>(used) == text.size()) {
    return vn::nav::decimalYear(y, m, d);
  }
  char* end = nullptr;
  const double year = std::strtod(text.c_str(), &end);
  if (end != text.c_str() && *end == '\0' && year > 1900 && year < 2200) return year;
  return Status::Error("--date " + text + ": expected YYYY-MM-DD or a decimal year such as 2026.95");
}

Result<double> referenceNorm(const MagArgs& a, std::string& described) {
  if (a.field_strength > 0.0) {
    described = "given";
    return a.field_strength;
  }
  if (a.lat > 999.0 || a.lon > 999.0) {
    return Status::Error("the field strength is needed: give --field-strength GAUSS, or --lat and --lon "
                         "(with --alt and --date) for the WMM2025 value");
  }
  auto year = parseDate(a.date);
  if (!year) return year.status();
  auto model = vn::nav::MagneticModel::load(a.data_dir + "/wmm/WMM2025.COF");
  if (!model) return model.status();
  if (Status s = model->checkDate(*year); !s.ok()) spdlog::warn("{}", s.message());
  const auto f = model->field(a.lat * kDeg, a.lon * kDeg, a.alt, *year);
  char buf[160];
  std::snprintf(buf, sizeof buf, "WMM2025 at %.5f, %.5f deg, %.0f m, %.3f", a.lat, a.lon, a.alt, *year);
  described = buf;
  return f.total_nT * 1e-5;
}

void keep(Samples& s, const RawImuRecord& r, bool align) {
  if (!r.has_mag || (align && !r.has_accel)) return;
  s.mag.push_back(r.mag);
  if (align) s.accel.push_back(r.accel);
  const auto ns = static_cast<std::int64_t>(r.time * 1e9);
  if (s.mag.size() == 1) s.first_ns = ns;
  s.last_ns = ns;
}

// Coverage for the progress line: from the ellipsoid through the samples so
// far (the raw directions mean nothing with 0.5 G of hard iron).
double progressCoverage(const std::vector<Eigen::Vector3d>& mag) {
  if (mag.size() < 50) return 0.0;
  auto fit = fitEllipsoid(mag);
  if (!fit) return 0.0;
  return sphereCoverage(mag, fit->shape, fit->centre);
}

vn::calibration_t toMessage(const CompensationResult& r, const Samples& s) {
  return toCalibrationMessage(r, s.first_ns, s.last_ns, s.source, nowMicros());
}

void printResult(const MagCalibration& cal, const std::string& reference) {
  const CompensationResult& r = cal.result;
  const double F = r.reference_norm;
  std::printf("magnetometer calibration: %d samples\n", r.n_samples);
  std::printf("  C = [[%.6f, %.6f, %.6f], [%.6f, %.6f, %.6f], [%.6f, %.6f, %.6f]]\n", r.C(0, 0), r.C(0, 1),
              r.C(0, 2), r.C(1, 0), r.C(1, 1), r.C(1, 2), r.C(2, 0), r.C(2, 1), r.C(2, 2));
  std::printf("  B = [%.6f, %.6f, %.6f]\n", r.B(0), r.B(1), r.B(2));
  std::printf("  field strength %.5f (%s)%s\n", F, reference.c_str(), cal.aligned ? ", aligned to gravity" : "");
  std::printf("  norm residual RMS before %.5f (%.2f %%), after %.5f (%.3f %%); max before %.5f, after %.5f%s\n",
              r.residual_rms_before, 100.0 * r.residual_rms_before / F, r.residual_rms_after,
              100.0 * r.residual_rms_after / F, r.residual_max_before, r.residual_max_after,
              r.samples_per_block > 1 ? " (means of blocks of up to --samples-per-block samples)" : "");
  if (r.samples_per_block > 1) {
    std::printf("  norm residual RMS after over the individual samples %.5f (%.3f %%)\n", r.residual_rms_after_raw,
                100.0 * r.residual_rms_after_raw / F);
  }
  if (r.recorded_with) {
    const RecordingRegisters& w = *r.recorded_with;
    std::printf("  recorded with register 23 C = [[%.6g, %.6g, %.6g], [%.6g, %.6g, %.6g], [%.6g, %.6g, %.6g]], "
                "B = [%.6g, %.6g, %.6g]%s\n", w.C(0, 0), w.C(0, 1), w.C(0, 2), w.C(1, 0), w.C(1, 1), w.C(1, 2),
                w.C(2, 0), w.C(2, 1), w.C(2, 2), w.B(0), w.B(1), w.B(2),
                w.rotation.isIdentity(0.0) ? ", register 26 identity" : ", register 26 not identity");
  } else {
    std::printf("  recording registers 23/26 unknown (not read from the device, no --recorded-with-factory)\n");
  }
  std::printf("  coverage %.1f %% of the sphere, condition number %.1f, outliers %d, iterations %d\n",
              100.0 * r.coverage, r.condition_number, cal.outliers, cal.iterations);
  if (cal.aligned) std::printf("  dip %.2f deg, dip scatter %.2f deg RMS\n", cal.dip_deg, cal.dip_residual_deg);
  std::printf("  verdict: %s - %s\n", verdictName(r.verdict), r.reason.c_str());
  std::fflush(stdout);
}

int runMag(const MagArgs& a) {
  std::string reference;
  auto F = referenceNorm(a, reference);
  if (!F) {
    spdlog::error("{}", F.message());
    return kExitUsage;
  }
  // Before a --live recording of minutes, not after it.
  if (auto bad = vn::cli::outputFileProblem(a.out); !bad.empty()) {
    spdlog::error("--out: {}", bad);
    return kExitInput;
  }
  // A file that is not a calibration (a user's config given as --out by
  // mistake) is refused now, not replaced after the recording.
  if (auto replaceable = replaceableCalibrationFile(a.out); !replaceable) {
    spdlog::error("--out: {}", replaceable.message());
    return kExitInput;
  }
  MagCalibrationOptions co;
  co.reference_norm = *F;
  co.min_samples = a.min_samples;
  co.loss_scale = a.loss_scale;
  co.loss = a.loss == "none" ? RobustLoss::kNone : a.loss == "cauchy" ? RobustLoss::kCauchy : RobustLoss::kHuber;
  co.samples_per_block = a.samples_per_block;
  const std::string calibration_channel = a.output_prefix.empty() ? "CALIBRATION" : a.output_prefix + "_CALIBRATION";
  std::optional<RecordingRegisters> recorded_with;
  if (a.recorded_with_factory) recorded_with = RecordingRegisters{};

  std::unique_ptr<lcm::LCM> lcm = std::make_unique<lcm::LCM>(a.lcm_url);
  if (!lcm->good()) {
    if (a.live || a.apply) {
      spdlog::error("cannot open LCM{}: {}", a.lcm_url.empty() ? "" : " at " + a.lcm_url, vn::cli::kLcmUrlHint);
      return kExitInput;
    }
    spdlog::warn("LCM unusable: CALIBRATION will not be published");
    lcm.reset();
  }
  const std::string imu_channel = a.prefix + "_IMU";
  Samples samples;
  std::optional<MagCalibration> continuous_result;

  if (!a.log.empty()) {
    auto records = readImuLog(a.log, imu_channel);
    if (!records) {
      spdlog::error("{}", records.message());
      return kExitInput;
    }
    for (const auto& r : *records) keep(samples, r, a.align);
    samples.source = a.log;
    if (samples.mag.empty()) {
      spdlog::error("{}: no {} message carries the uncompensated magnetometer (UncompMag){}", a.log, imu_channel,
                    a.align ? " with UncompAccel" : "");
      return kExitInput;
    }
  } else if (!a.input.empty()) {
    auto rows = readTextSamples(a.input);
    if (!rows) {
      spdlog::error("{}", rows.message());
      return kExitInput;
    }
    samples.mag = rows->value;
    samples.first_ns = static_cast<std::int64_t>(rows->time.front() * 1e9);
    samples.last_ns = static_cast<std::int64_t>(rows->time.back() * 1e9);
    samples.source = a.input;
  } else {
    samples.source = "live";
    // Room for the whole recording at the IMU's 800 Hz up front: no growth per message.
    const auto expected = static_cast<std::size_t>(std::min(a.duration * 800.0 + 1000.0, 4e6));
    samples.mag.reserve(expected);
    if (a.align) samples.accel.reserve(expected);
    std::optional<MagOnlineCalibrator> online;
    if (a.continuous) {
      MagOnlineOptions oo;
      oo.calibration = co;
      oo.convergence = a.convergence;
      auto created = MagOnlineCalibrator::create(oo);
      if (!created) {
        spdlog::error("{}", created.message());
        return kExitUsage;
      }
      online.emplace(std::move(*created));
    }
    struct Live {
      Samples* samples;
      std::optional<MagOnlineCalibrator>* online;
      lcm::LCM* lcm;
      bool align;
      const std::string* channel;
      void onImu(const lcm::ReceiveBuffer*, const std::string&, const vn::imu_t* m) {
        const RawImuRecord r = toRawImuRecord(*m);
        const std::size_t before = samples->mag.size();
        keep(*samples, r, align);
        if (!*online || samples->mag.size() == before) return;
        if ((*online)->add(r.mag)) {
          const auto& est = *(*online)->estimate();
          const vn::calibration_t msg = toMessage(est.result, *samples);
          lcm->publish(*channel, &msg);
          std::fprintf(stderr, "\nupdate %d: %s, residual %.2f %%, coverage %.0f %%\n", (*online)->updates(),
                       verdictName(est.result.verdict), est.residual_percent_after, 100.0 * est.result.coverage);
        }
      }
    } live{&samples, &online, lcm.get(), a.align, &calibration_channel};
    // UncompMag carries registers 23 and 26 as they are now: read them, so
    // the result says what it is relative to (register_value.h).
    if (!recorded_with) {
      RegisterClientOptions ro;
      ro.prefix = a.prefix;
      ro.reply_timeout = std::chrono::milliseconds(2000);
      RegisterClient client(*lcm, ro);
      auto now = readRecordingRegisters(client, SensorKind::kMag);
      if (now) {
        recorded_with = *now;
      } else {
        spdlog::warn("registers 23/26 in effect while recording are unknown ({}); the result cannot be applied "
                     "later without --recorded-with-current", now.message());
      }
    }
    auto* sub = lcm->subscribe(imu_channel, &Live::onImu, &live);
    std::signal(SIGINT, onSignal);
    std::signal(SIGTERM, onSignal);
    std::fprintf(stderr, "vn-calib mag: recording %s for %.0f s; turn the sensor through all orientations "
                         "(Ctrl-C to finish early)\n", imu_channel.c_str(), a.duration);
    const auto start = std::chrono::steady_clock::now();
    auto next_progress = start;
    while (!g_stop) {
      const auto now = std::chrono::steady_clock::now();
      const double elapsed = std::chrono::duration<double>(now - start).count();
      if (elapsed >= a.duration) break;
      if (now >= next_progress) {
        const double cov = online ? online->coverage() : progressCoverage(samples.mag);
        std::fprintf(stderr, "\r  %5.0f s  samples %7zu  coverage %5.1f %%   ", elapsed, samples.mag.size(),
                     100.0 * cov);
        next_progress = now + std::chrono::seconds(1);
      }
      lcm->handleTimeout(100);
    }
    std::fprintf(stderr, "\n");
    lcm->unsubscribe(sub);
    if (online && online->estimate()) continuous_result = *online->estimate();
    if (samples.mag.empty()) {
      spdlog::error("no {} message with the uncompensated magnetometer arrived: is vn-driver running with "
                    "--prefix {} on this LCM URL, and UncompMag in its outputs?", imu_channel, a.prefix);
      return kExitInput;
    }
  }

  Result<MagCalibration> cal = Status::Error("unset");
  if (continuous_result) {
    cal = *continuous_result;
  } else {
    cal = calibrateMagnetometer(samples.mag, co, samples.accel);
  }
  if (!cal) {
    spdlog::error("{}", cal.message());
    return kExitInput;
  }
  cal->result.recorded_with = recorded_with;
  printResult(*cal, reference);
  if (lcm) {
    const vn::calibration_t msg = toMessage(cal->result, samples);
    lcm->publish(calibration_channel, &msg);
  }

  // Keep accel/gyro results already in the file; read again now, as another
  // solve may have written it during the recording.
  auto existing = replaceableCalibrationFile(a.out);
  if (!existing) {
    spdlog::error("--out: {}; the result above is not written", existing.message());
    return kExitInput;
  }
  CalibrationFile file = std::move(*existing);
  file.mag = cal->result;
  if (Status s = writeCalibrationFile(a.out, file); !s.ok()) {
    spdlog::error("{}", s.message());
    return kExitInput;
  }
  std::printf("  written to %s\n", a.out.c_str());
  if (!a.plots.empty()) {
    auto plots = writeMagCalibrationPlots(a.plots, samples.mag, cal->result);
    if (!plots) spdlog::warn("plots: {}", plots.message());
    else std::printf("  plots: %s\n", plots->png.c_str());
  }
  const bool accepted = cal->result.verdict == Verdict::kAccept;
  if (a.apply) {
    RegisterClientOptions ro;
    ro.prefix = a.prefix;
    RegisterClient client(*lcm, ro);
    ApplyOptions ao;
    ao.save = a.save;
    ao.force = a.force;
    ao.recorded_with_current = a.recorded_with_current;
    auto applied = applyCompensation(client, cal->result, ao);
    if (!applied) {
      spdlog::error("--apply: {}", applied.message());
      return accepted || a.force ? kExitApply : kExitVerdict;
    }
    std::printf("  register 23 written and read back: ");
    for (const auto& v : applied->values) std::printf("%s ", v.c_str());
    std::printf("\n  %s\n", applied->saved ? "saved to non-volatile memory (Write Settings)"
                                           : "not saved: lost at the next reset (use --save to keep it)");
  }
  return accepted ? kExitOk : kExitVerdict;
}

}  // namespace

void addMagCommand(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<MagArgs>();
  auto* mag = app.add_subcommand(
      "mag",
      "Magnetometer hard/soft-iron calibration, X = C (M - B) of register 23, with |X| = the local field.\n"
      "Input is the uncompensated magnetometer (UncompMag: includes register 23 as it was while recording;\n"
      "registers 23 and 26 are read at the start of --live and stored as recorded_with; --apply composes with them).  Prints the solution, publishes\n"
      "it on CALIBRATION and writes --out (key `mag`; other keys in an existing file are kept).  An --out that\n"
      "exists and is not a calibration file is refused (exit 2) before anything is recorded or read.\n"
      "Exit codes: 0 accept (and applied); 1 bad flags; 2 input/LCM/result file; 3 verdict not accept;\n"
      "4 --apply failed.");
  auto* source = mag->add_option_group("source", "Where the samples come from (exactly one)");
  source->add_flag("--live", args->live, "Record <prefix>_IMU from LCM for --duration seconds (progress on stderr)");
  source->add_option("--log", args->log, "An LCM log with <prefix>_IMU messages (lcm-logger)")->check(CLI::ExistingFile);
  source->add_option("--input", args->input, "A text file, `time x y z` per line, any unit (give --field-strength in it)")
      ->check(CLI::ExistingFile);
  source->require_option(1);
  mag->add_option("--field-strength", args->field_strength, "The field magnitude to scale to (Gauss for device data)")
      ->check(vn::cli::Positive());
  mag->add_option("--lat", args->lat, "Latitude for WMM2025 [deg]")->check(CLI::Range(-90.0, 90.0));
  mag->add_option("--lon", args->lon, "Longitude for WMM2025 [deg]")->check(CLI::Range(-180.0, 180.0));
  mag->add_option("--alt", args->alt, "Height above the WGS-84 ellipsoid for WMM2025 [m]")->capture_default_str();
  mag->add_option("--date", args->date, "Date for WMM2025: YYYY-MM-DD or a decimal year (default: today, UTC)");
  mag->add_option("--out", args->out,
                  "Result YAML to write (calibration_result.h format): a new file or a calibration file, replaced "
                  "atomically; any other existing file is refused")->required();
  mag->add_option("--plots", args->plots, "Folder for the gnuplot script, data and mag_calibration.png");
  auto* apply = mag->add_flag("--apply", args->apply,
                              "Write register 23 through vn-driver's register service (vn-driver --allow-writes), "
                              "read it back and compare");
  mag->add_flag("--save", args->save, "With --apply: also Write Settings (non-volatile)")->needs(apply);
  mag->add_flag("--force", args->force, "With --apply: apply a verdict other than accept")->needs(apply);
  mag->add_option("--prefix", args->prefix, "Channel prefix: <prefix>_IMU, <prefix>_REG_REQ/_REG_REPLY")
      ->capture_default_str();
  mag->add_option("--output-prefix", args->output_prefix,
                  "Publish on <output-prefix>_CALIBRATION instead of CALIBRATION (a second device)");
  mag->add_flag("--recorded-with-factory", args->recorded_with_factory,
                "Declare that registers 23 and 26 were at their factory values (identity, zero) while the samples "
                "were recorded; stored in --out as recorded_with (--live reads them from the device instead)");
  mag->add_flag("--recorded-with-current", args->recorded_with_current,
                "With --apply, when the recording registers are unknown: compose with registers 23 and 26 as the "
                "device holds them now")->needs(apply);
  mag->add_option("--samples-per-block", args->samples_per_block,
                  "Average up to N consecutive samples into each fitted block (1: off); the raw-sample residual "
                  "is printed too")->capture_default_str()->check(CLI::Range(1, 1000));
  mag->add_option("--lcm-url", args->lcm_url, "LCM URL (default: $LCM_DEFAULT_URL or LCM's default)");
  mag->add_flag("--continuous", args->continuous,
                                   "With --live: refine continuously, publishing CALIBRATION at each update");
  mag->add_option("--convergence", args->convergence,
                  "--continuous: fraction of the way each update moves the published solution (0-1]")
      ->capture_default_str()->check(CLI::Range(0.001, 1.0));
  mag->add_option("--duration", args->duration, "--live: seconds to record")->capture_default_str()
      ->check(vn::cli::Positive());
  mag->add_option("--min-samples", args->min_samples, "Fewer samples than this are rejected")->capture_default_str()
      ->check(vn::cli::Positive());
  mag->add_flag("--align-to-accel", args->align,
                "Also solve the rotation to the accelerometer frame from gravity directions (live/log: UncompAccel; "
                "hold the sensor still or turn it slowly)");
  mag->add_option("--loss", args->loss, "Robust loss: huber, cauchy or none")->capture_default_str()
      ->check(CLI::IsMember({"huber", "cauchy", "none"}));
  mag->add_option("--loss-scale", args->loss_scale, "Where the loss turns robust, fraction of the field")
      ->capture_default_str()->check(CLI::Range(1e-4, 0.5));
  mag->add_option("--data-dir", args->data_dir, "Folder with wmm/WMM2025.COF")->capture_default_str();
  mag->callback([args, &exit_code] {
    if (args->continuous && !args->live) {
      std::fprintf(stderr, "vn-calib mag: --continuous needs --live\n");
      exit_code = kExitUsage;
      return;
    }
    if (args->align && !args->input.empty()) {
      std::fprintf(stderr, "vn-calib mag: --align-to-accel needs --live or --log (a text file has no accelerometer)\n");
      exit_code = kExitUsage;
      return;
    }
    exit_code = runMag(*args);
  });
}

}  // namespace vn::calib_app
