// vn-report: an LCM log to one HTML page of plots and an accuracy table, or
// (--live) a one-line status of the running stack against the simulator's truth.
#include <lcm/lcm-cpp.hpp>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <optional>

#include "vn/protocol/cli_checks.h"
#include "vn/report/driver_counters.h"
#include "vn/report/html_report.h"
#include "vn/report/live_status.h"
#include "vn/report/mag_check.h"
#include "vn/report/nav_file_accuracy.h"
#include "vn/estimator/i2nav_format.h"
#include "vn/report/nav_error.h"

namespace {

std::atomic<bool> g_stop{false};
void onSignal(int) { g_stop = true; }

// Collects the newest solutions and a few seconds of truth from the bus.
class LiveState {
 public:
  void onMessage(const lcm::ReceiveBuffer* rbuf, const std::string&) {
    vn::report::LogData one;
    vn::report::addMessage(one, rbuf->data, static_cast<int>(rbuf->data_size));
    if (!one.estimator.empty()) keep(estimator, one.estimator.back());
    if (!one.device.empty()) keep(device, one.device.back());
    if (!one.heave.empty()) heave = one.heave.back();
    if (!one.truth.empty()) {
      truth.push_back(one.truth.back());
      // Two seconds of truth at any speed-up covers the solutions' latency.
      while (truth.size() > 2 && truth.back().time_startup_ns - truth.front().time_startup_ns > 2'000'000'000)
        truth.pop_front();
    }
  }
  // The newest solution the truth received so far covers (truth may lag the
  // solutions by a few messages), with the truth at its time; the newest
  // solution alone when there is no truth.
  struct Pair {
    std::optional<vn::report::NavSample> solution;
    std::optional<vn::report::TruthSample> truth;
  };
  Pair latest(const std::deque<vn::report::NavSample>& solutions) const {
    Pair p;
    if (solutions.empty()) return p;
    p.solution = solutions.back();
    if (truth.empty()) return p;
    const std::vector<vn::report::TruthSample> v(truth.begin(), truth.end());
    for (auto it = solutions.rbegin(); it != solutions.rend(); ++it)
      if (auto t = vn::report::interpolateTruth(v, it->time_startup_ns)) {
        p.solution = *it;
        p.truth = t;
        break;
      }
    return p;
  }
  std::deque<vn::report::NavSample> estimator, device;
  std::deque<vn::report::TruthSample> truth;
  std::optional<vn::report::HeaveSample> heave;

 private:
  static void keep(std::deque<vn::report::NavSample>& q, const vn::report::NavSample& s) {
    q.push_back(s);
    if (q.size() > 512) q.pop_front();
  }
};

int runLive(const std::string& prefix, const std::string& url, double interval_s, double duration_s) {
  lcm::LCM lcm(url);
  if (!lcm.good()) {
    std::fprintf(stderr, "vn-report: cannot reach LCM at '%s'; check --lcm-url (e.g. udpm://239.255.76.67:7667?ttl=0)\n",
                 url.c_str());
    return 2;
  }
  LiveState state;
  const std::string p = prefix.empty() ? "" : prefix + "_";
  lcm.subscribe(".*INS_STATE|" + p + "INS|.*SIM_TRUTH|.*HEAVE", &LiveState::onMessage, &state);
  const bool tty = ::isatty(1);
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  auto next = start;
  while (!g_stop) {
    lcm.handleTimeout(50);
    const auto now = Clock::now();
    if (now < next) continue;
    // Only a ship moves up and down: other scenarios' truth heave is 0 and not worth a column.
    const bool show_true_heave = !state.truth.empty() && state.truth.back().heave_m != 0.0;
    next = now + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(interval_s));
    std::string line;
    if (!state.truth.empty()) {
      char t[32];
      std::snprintf(t, sizeof t, "sim t %7.1f s | ",
                    static_cast<double>(state.truth.back().time_startup_ns) * 1e-9);
      line = t;
    }
    if (!state.estimator.empty()) {
      const auto e = state.latest(state.estimator);
      line += vn::report::formatLiveStatus("vn-estimator", e.solution, e.truth) + " | ";
    }
    const auto d = state.latest(state.device);
    line += vn::report::formatLiveStatus("device", d.solution, d.truth);
    if (state.heave) {
      std::optional<vn::report::TruthSample> t;
      if (!state.truth.empty()) {
        const std::vector<vn::report::TruthSample> v(state.truth.begin(), state.truth.end());
        t = vn::report::interpolateTruth(v, state.heave->time_startup_ns);
      }
      line += " | " + vn::report::formatHeaveStatus(*state.heave, t);
    } else if (show_true_heave && !state.truth.empty()) {
      char h[64];
      std::snprintf(h, sizeof h, " | true heave %+.2f m (no HEAVE yet)", state.truth.back().heave_m);
      line += h;
    }
    if (tty) std::printf("\r\033[K%s", line.c_str());
    else std::printf("%s\n", line.c_str());
    std::fflush(stdout);
    if (duration_s > 0 && std::chrono::duration<double>(now - start).count() >= duration_s) break;
  }
  if (tty) std::printf("\n");
  return 0;
}

// --nav RESULT --truth TRUTH: the accuracy table of two .nav files.
int scoreNavFiles(const std::string& nav_path, const std::string& truth_path,
                  const vn::report::NavFileScoreOptions& options) {
  auto result = vn::estimator::readI2navNavFile(nav_path);
  if (!result) {
    std::fprintf(stderr, "vn-report: %s\n", result.message().c_str());
    return 1;
  }
  auto truth = vn::estimator::readI2navNavFile(truth_path);
  if (!truth) {
    std::fprintf(stderr, "vn-report: %s\n", truth.message().c_str());
    return 1;
  }
  auto row = vn::report::navFileAccuracy(std::filesystem::path(nav_path).filename().string(), *result, *truth, options);
  if (!row) {
    std::fprintf(stderr, "vn-report: %s against %s: %s\n", nav_path.c_str(), truth_path.c_str(), row.message().c_str());
    return 1;
  }
  std::printf("%s", vn::report::formatAccuracyTable({*row}).c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "vn-report: turns an LCM log (lcm-logger) of the stack into one HTML page with gnuplot plots -\n"
      "trajectory, attitude, velocity, errors against SIM_TRUTH with the 1-sigma the solutions claim, heave,\n"
      "driver health (VN200_STATUS), calibration results (CALIBRATION) - and prints the accuracy table (RMS\n"
      "errors against SIM_TRUTH) and the driver's counters of the last VN200_STATUS on stdout.  With --live it prints a status line of the running stack instead.\n"
      "With --nav RESULT.nav --truth TRUTH.nav it prints the same accuracy table for i2Nav/KF-GINS .nav files\n"
      "(vn-estimator --imu/--gnss, KF-GINS or any filter, against vn-sim --export-i2nav's truth.nav).\n"
      "The report folder is whole or not at all: built beside --out and renamed onto it when gnuplot has drawn\n"
      "every plot; when gnuplot fails, --out is left as it was (a previous report kept) and gnuplot's messages\n"
      "are in OUT.gnuplot.log.\n\n"
      "Exit codes: 0 done; 1 bad flags, unreadable log, an --out that is not a report folder, or gnuplot\n"
      "failure; 2 cannot reach LCM (--live)."};
  std::string log_path, out_dir, prefix = "VN200", lcm_url, gnuplot = "gnuplot";
  bool live = false;
  double interval = 0.5, duration = 0;
  std::string nav_path, nav_truth_path;
  vn::report::NavFileScoreOptions nav_options;
  app.add_option("log", log_path, "LCM log file to report on")->check(CLI::ExistingFile);
  app.add_option("--out", out_dir,
                 "Folder for index.html and the plots (default: LOG's name + .report): new, empty or a previous "
                 "report (replaced whole); any other existing folder is refused");
  app.add_option("--gnuplot", gnuplot, "gnuplot program")->capture_default_str();
  app.add_flag("--live", live, "Print a live status line from the bus instead of reading a log");
  app.add_option("--prefix", prefix, "--live: the driver's channel prefix (<prefix>_INS)")->capture_default_str();
  app.add_option("--lcm-url", lcm_url, "--live: LCM URL (default: $LCM_DEFAULT_URL or LCM's default)");
  app.add_option("--interval", interval, "--live: seconds between status lines")
      ->check(CLI::Range(0.05, 60.0))
      ->capture_default_str();
  app.add_option("--duration", duration, "--live: stop after this many seconds (0: until SIGINT/SIGTERM)")
      ->check(vn::cli::NonNegative())
      ->capture_default_str();
  auto* nav_flag = app.add_option("--nav", nav_path, "An i2Nav .nav result to score against --truth")
                       ->check(CLI::ExistingFile);
  app.add_option("--truth", nav_truth_path, "--nav: the true .nav (vn-sim --export-i2nav writes truth.nav)")
      ->check(CLI::ExistingFile)
      ->needs(nav_flag);
  nav_flag->needs("--truth");
  app.add_option("--skip", nav_options.skip_s, "--nav: seconds after the truth's start left out (alignment)")
      ->check(vn::cli::NonNegative())
      ->capture_default_str();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help is 0; every bad flag is the documented 1 (CLI11's own codes vary by error).
    return app.exit(e) == 0 ? 0 : 1;
  }

  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  if (!nav_path.empty()) {
    if (live || !log_path.empty()) {
      std::fprintf(stderr, "vn-report: give one of LOG.lcm, --live or --nav RESULT.nav --truth TRUTH.nav\n");
      return 1;
    }
    return scoreNavFiles(nav_path, nav_truth_path, nav_options);
  }
  if (live) {
    if (!log_path.empty()) {
      std::fprintf(stderr, "vn-report: give either LOG.lcm or --live, not both\n");
      return 1;
    }
    return runLive(prefix, lcm_url, interval, duration);
  }
  if (log_path.empty()) {
    std::fprintf(stderr, "vn-report: give an LCM log (vn-report LOG.lcm) or --live; see --help\n");
    return 1;
  }
  auto data = vn::report::readLog(log_path);
  if (!data) {
    std::fprintf(stderr, "vn-report: %s\n", data.message().c_str());
    return 1;
  }
  vn::report::sortByTime(*data);
  vn::report::ReportOptions options;
  options.out_dir = out_dir.empty() ? log_path + ".report" : out_dir;
  options.source = log_path;
  options.gnuplot = gnuplot;
  options.title = "vnstack report: " + std::filesystem::path(log_path).filename().string();
  auto files = vn::report::writeReport(*data, options);
  if (!files) {
    std::fprintf(stderr, "vn-report: %s\n", files.message().c_str());
    return 1;
  }
  if (files->accuracy.empty())
    std::printf("no SIM_TRUTH (or no solution) in %s: no accuracy table\n", log_path.c_str());
  else
    std::printf("%s", vn::report::formatAccuracyTable(files->accuracy).c_str());
  if (auto check = vn::report::checkMagCalibration(*data)) std::printf("%s\n", check->summary.c_str());
  if (!data->status.empty()) std::printf("%s\n", vn::report::formatDriverCounters(data->status.back()).c_str());
  std::printf("report: %s\n", files->html.c_str());
  return 0;
}
