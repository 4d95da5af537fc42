#include "vn/report/html_report.h"

#include <sys/wait.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>

#include "vn/nav/wgs84.h"
#include "vn/report/driver_counters.h"
#include "vn/report/mag_check.h"
#include "vn/report/report_folder.h"

namespace vn::report {
namespace fs = std::filesystem;
namespace {

constexpr double kDeg = M_PI / 180.0;

std::string shellQuote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += (c == '\'') ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

std::string htmlEscape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '&': out += "&amp;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

// Time axis: seconds since the first device time stamp in the log.
struct TimeBase {
  int64_t t0 = std::numeric_limits<int64_t>::max();
  void see(int64_t t) { t0 = std::min(t0, t); }
  double operator()(int64_t t) const { return static_cast<double>(t - t0) * 1e-9; }
};

// North/east of a position relative to the origin, on the ellipsoid's radii at the origin.
struct LocalFrame {
  bool set = false;
  double lat0 = 0, lon0 = 0, rm = 0, rn = 0;
  void origin(double lat_deg, double lon_deg) {
    if (set) return;
    set = true;
    lat0 = lat_deg;
    lon0 = lon_deg;
    rm = nav::meridianRadius(lat_deg * kDeg);
    rn = nav::primeVerticalRadius(lat_deg * kDeg);
  }
  double north(double lat_deg) const { return (lat_deg - lat0) * kDeg * rm; }
  double east(double lon_deg) const { return (lon_deg - lon0) * kDeg * rn * std::cos(lat0 * kDeg); }
};

class Csv {
 public:
  explicit Csv(const fs::path& path) : path_(path), out_(path) {}
  bool ok() const { return static_cast<bool>(out_); }
  const fs::path& path() const { return path_; }
  void row(std::initializer_list<double> values) {
    bool first = true;
    for (double v : values) {
      out_ << (first ? "" : " ") << v;
      first = false;
    }
    out_ << '\n';
  }

 private:
  fs::path path_;
  std::ofstream out_;
};

// Every n-th sample, so a plot has at most about kMaxPoints of them: a 10x demo log
// holds 10^5-10^6 per channel, which gnuplot draws slowly and no PNG can show.
constexpr size_t kMaxPoints = 4000;
size_t stride(size_t n) { return std::max<size_t>(1, n / kMaxPoints); }

// NOT_TRACKING solutions are left out of the plots: they carry no solution (zeros).
Status writeNav(const fs::path& path, const std::vector<NavSample>& nav, const TimeBase& tb, const LocalFrame& lf) {
  Csv csv(path);
  if (!csv.ok()) return Status::Error("cannot write " + path.string());
  const size_t step = stride(nav.size());
  for (size_t i = 0; i < nav.size(); i += step) {
    const NavSample& s = nav[i];
    if (s.mode == 0) continue;
    csv.row({tb(s.time_startup_ns), lf.north(s.lat_deg), lf.east(s.lon_deg), s.alt_m, s.ypr_deg[0], s.ypr_deg[1],
             s.ypr_deg[2], s.vel_ned_mps[0], s.vel_ned_mps[1], s.vel_ned_mps[2], static_cast<double>(s.mode)});
  }
  return Status::Ok();
}

Status writeErrors(const fs::path& path, const std::vector<NavError>& errors, const TimeBase& tb) {
  Csv csv(path);
  if (!csv.ok()) return Status::Error("cannot write " + path.string());
  const size_t step = stride(errors.size());
  for (size_t i = 0; i < errors.size(); i += step) {
    const NavError& e = errors[i];
    if (e.mode == 0) continue;
    csv.row({tb(e.time_startup_ns), e.pos_ned_m[0], e.pos_ned_m[1], e.pos_ned_m[2], e.vel_ned_mps[0],
             e.vel_ned_mps[1], e.vel_ned_mps[2], e.ypr_deg[0], e.ypr_deg[1], e.ypr_deg[2], e.pos_sigma_ned_m[0],
             e.pos_sigma_ned_m[1], e.pos_sigma_ned_m[2], e.vel_sigma_ned_mps[0], e.vel_sigma_ned_mps[1],
             e.vel_sigma_ned_mps[2], e.att_sigma_deg[0], e.att_sigma_deg[1], e.att_sigma_deg[2]});
  }
  return Status::Ok();
}

struct Series {
  std::string file, label;
};

// "plot" arguments for column `col` of each series against column 1.
std::string plotLines(const std::vector<Series>& series, int col, const std::string& extra = "") {
  std::string s;
  for (const Series& x : series) {
    if (!s.empty()) s += ", ";
    s += "'" + x.file + "' using 1:" + std::to_string(col) + " with lines title '" + x.label + "'";
  }
  return s + extra;
}

}  // namespace

std::vector<Accuracy> accuracyRows(const LogData& data) {
  std::vector<Accuracy> rows;
  if (data.truth.empty()) return rows;
  if (!data.estimator.empty()) rows.push_back(accuracy("vn-estimator (INS_STATE)", navErrors(data.estimator, data.truth)));
  if (!data.device.empty()) rows.push_back(accuracy("device INS (VN200_INS)", navErrors(data.device, data.truth)));
  return rows;
}

namespace {

// Everything of the report but the PNGs into `dir`: the CSVs, report.gp (the
// PNGs it draws listed in ReportFiles::plots, as names in `dir`) and the page.
Result<ReportFiles> writeFiles(const LogData& data, const ReportOptions& options, const fs::path& dir) {
  TimeBase tb;
  LocalFrame lf;
  for (const auto& s : data.truth) tb.see(s.time_startup_ns);
  for (const auto& s : data.estimator) tb.see(s.time_startup_ns);
  for (const auto& s : data.device) tb.see(s.time_startup_ns);
  for (const auto& s : data.heave) tb.see(s.time_startup_ns);
  if (tb.t0 == std::numeric_limits<int64_t>::max()) tb.t0 = 0;
  if (!data.truth.empty()) lf.origin(data.truth.front().lat_deg, data.truth.front().lon_deg);
  else if (!data.estimator.empty()) lf.origin(data.estimator.front().lat_deg, data.estimator.front().lon_deg);
  else if (!data.device.empty()) lf.origin(data.device.front().lat_deg, data.device.front().lon_deg);

  ReportFiles files;
  files.html = (dir / "index.html").string();
  files.accuracy = accuracyRows(data);

  // Data files for gnuplot.
  std::vector<Series> nav;
  if (!data.truth.empty()) {
    Csv csv(dir / "truth.csv");
    if (!csv.ok()) return Status::Error("cannot write " + csv.path().string());
    const size_t step = stride(data.truth.size());
    for (size_t i = 0; i < data.truth.size(); i += step) {
      const TruthSample& s = data.truth[i];
      csv.row({tb(s.time_startup_ns), lf.north(s.lat_deg), lf.east(s.lon_deg), s.alt_m, s.ypr_deg[0], s.ypr_deg[1],
               s.ypr_deg[2], s.vel_ned_mps[0], s.vel_ned_mps[1], s.vel_ned_mps[2], s.heave_m});
    }
    nav.push_back({"truth.csv", "truth (SIM\\_TRUTH)"});
  }
  std::vector<Series> err;
  if (!data.estimator.empty()) {
    if (Status st = writeNav(dir / "estimator.csv", data.estimator, tb, lf); !st) return st;
    nav.push_back({"estimator.csv", "vn-estimator"});
    if (!data.truth.empty()) {
      if (Status st = writeErrors(dir / "estimator_err.csv", navErrors(data.estimator, data.truth), tb); !st)
        return st;
      err.push_back({"estimator_err.csv", "vn-estimator"});
    }
  }
  if (!data.device.empty()) {
    if (Status st = writeNav(dir / "device.csv", data.device, tb, lf); !st) return st;
    nav.push_back({"device.csv", "device INS"});
    if (!data.truth.empty()) {
      if (Status st = writeErrors(dir / "device_err.csv", navErrors(data.device, data.truth), tb); !st) return st;
      err.push_back({"device_err.csv", "device INS"});
    }
  }
  if (!data.heave.empty()) {
    Csv csv(dir / "heave.csv");
    Csv delayed(dir / "heave_delayed.csv");
    if (!csv.ok() || !delayed.ok()) return Status::Error("cannot write heave CSVs in " + dir.string());
    const size_t step = stride(data.heave.size());
    for (size_t i = 0; i < data.heave.size(); i += step) {
      const HeaveSample& s = data.heave[i];
      if (s.valid) csv.row({tb(s.time_startup_ns), s.heave_m, s.heave_rate_mps});
      if (s.has_delayed) delayed.row({tb(s.delayed_time_startup_ns), s.delayed_heave_m});
    }
  }
  if (!data.status.empty()) {
    Csv csv(dir / "status.csv");
    if (!csv.ok()) return Status::Error("cannot write " + csv.path().string());
    const int64_t u0 = data.status.front().utime;
    for (const StatusSample& s : data.status)
      csv.row({static_cast<double>(s.utime - u0) * 1e-6, s.imu_rate_hz, static_cast<double>(s.link_state),
               static_cast<double>(s.crc_failures + s.checksum_failures), static_cast<double>(s.resyncs),
               static_cast<double>(s.reconnects), static_cast<double>(s.device_errors),
               static_cast<double>(s.packets_unexpected), static_cast<double>(s.packets_implausible),
               static_cast<double>(s.packets_unframed), static_cast<double>(s.packets_undecodable)});
  }

  const bool mag_plot = !data.mag.empty() && !data.calibration.empty();
  if (mag_plot) {
    Csv csv(dir / "mag.csv");
    if (!csv.ok()) return Status::Error("cannot write " + csv.path().string());
    const size_t step = stride(data.mag.size());
    for (size_t i = 0; i < data.mag.size(); i += step)
      csv.row({tb(data.mag[i].time_startup_ns), data.mag[i].norm_gauss,
               static_cast<double>(data.mag[i].calibrations_before)});
  }

  // The gnuplot script.
  std::string gp =
      "set terminal pngcairo size 1000,700 noenhanced\n"
      "set grid\nset key outside right top\n";
  auto plot = [&](const std::string& png) {
    files.plots.push_back(png);
    gp += "set output '" + png + "'\n";
  };
  const char* axes[3] = {"north", "east", "down"};
  const char* att[3] = {"yaw", "pitch", "roll"};
  if (!nav.empty()) {
    plot("trajectory.png");
    gp += "set title 'Trajectory'\nset xlabel 'east [m]'\nset ylabel 'north [m]'\nset size ratio -1\n";
    std::string p;
    for (const Series& x : nav) p += (p.empty() ? "" : ", ") + ("'" + x.file + "' using 3:2 with lines title '" + x.label + "'");
    gp += "plot " + p + "\nset size noratio\nunset title\n";

    plot("attitude.png");
    gp += "set multiplot layout 4,1 title 'Attitude'\nset xlabel 'time [s]'\n";
    for (int i = 0; i < 3; ++i)
      gp += std::string("set ylabel '") + att[i] + " [deg]'\nplot " + plotLines(nav, 5 + i) + "\n";
    gp += "unset multiplot\n";

    plot("velocity.png");
    gp += "set multiplot layout 4,1 title 'Velocity'\n";
    for (int i = 0; i < 3; ++i)
      gp += std::string("set ylabel 'v ") + axes[i] + " [m/s]'\nplot " + plotLines(nav, 8 + i) + "\n";
    gp += "unset multiplot\n";
  }
  if (!err.empty()) {
    // Errors with the solution's own +/-1 sigma (dashed).
    auto errPlot = [&](const std::string& png, const std::string& title, const char* const* names,
                       const std::string& unit, int err_col, int sigma_col) {
      plot(png);
      gp += "set multiplot layout 4,1 title '" + title + "'\n";
      for (int i = 0; i < 3; ++i) {
        std::string p;
        for (const Series& x : err) {
          const std::string c = std::to_string(err_col + i), s = std::to_string(sigma_col + i);
          p += (p.empty() ? "" : ", ") + ("'" + x.file + "' using 1:" + c + " with lines title '" + x.label +
                                          " error', '" + x.file + "' using 1:" + s + " with lines dt 2 title '" +
                                          x.label + " +1 sigma', '" + x.file + "' using 1:(-$" + s +
                                          ") with lines dt 2 title '-1 sigma'");
        }
        gp += std::string("set ylabel '") + names[i] + " [" + unit + "]'\nplot " + p + "\n";
      }
      gp += "unset multiplot\n";
    };
    errPlot("error_position.png", "Position error against truth, with 1 sigma", axes, "m", 2, 11);
    errPlot("error_velocity.png", "Velocity error against truth, with 1 sigma", axes, "m/s", 5, 14);
    errPlot("error_attitude.png", "Attitude error against truth, with 1 sigma", att, "deg", 8, 17);
  }
  if (!data.heave.empty()) {
    plot("heave.png");
    gp += "set title 'Heave (positive down)'\nset xlabel 'time [s]'\nset ylabel 'heave [m]'\nplot "
          "'heave.csv' using 1:2 with lines title 'real-time heave', "
          "'heave_delayed.csv' using 1:2 with lines title 'delayed heave (at its own time)'";
    if (!data.truth.empty()) gp += ", 'truth.csv' using 1:11 with lines title 'true heave'";
    gp += "\nunset title\n";
  }
  if (!data.status.empty()) {
    gp += "set terminal pngcairo size 1000,900 noenhanced\n";  // four panels
    plot("driver_health.png");
    gp += "set multiplot layout 4,1 title 'Driver health (VN200_STATUS)'\nset xlabel 'host time [s]'\n"
          "set ylabel 'IMU rate [Hz]'\nplot 'status.csv' using 1:2 with lines title 'IMU messages/s'\n"
          "set ylabel 'link state'\nset ytics ('DISC' 0, 'CONN' 1, 'CONF' 2, 'STREAM' 3, 'STALL' 4)\n"
          "set yrange [-0.5:4.5]\nplot 'status.csv' using 1:3 with steps title 'link'\n"
          "set ytics autofreq\nset yrange [*:*]\nset ylabel 'count'\n"
          "plot 'status.csv' using 1:4 with steps title 'CRC/checksum failures', 'status.csv' using 1:5 with "
          "steps title 'resyncs', 'status.csv' using 1:6 with steps title 'reconnects', 'status.csv' using 1:7 "
          "with steps title 'device errors'\n"
          "set ylabel 'not published'\n"
          "plot 'status.csv' using 1:8 with steps title 'unexpected', 'status.csv' using 1:9 with steps title "
          "'implausible', 'status.csv' using 1:10 with steps title 'unframed', 'status.csv' using 1:11 with steps "
          "title 'undecodable'\nunset multiplot\nset terminal pngcairo size 1000,700 noenhanced\n";
  }
  if (mag_plot) {
    plot("magnetometer.png");
    gp += "set title 'Compensated magnetometer |B| (constant once hard/soft iron are removed)'\n"
          "set xlabel 'time [s]'\nset ylabel '|B| [Gauss]'\nset y2label 'CALIBRATION messages so far'\n"
          "set y2tics\nplot 'mag.csv' using 1:2 with dots title '|B|', 'mag.csv' using 1:3 axes x1y2 with steps "
          "title 'calibrations'\nunset y2tics\nunset y2label\nunset title\n";
  }
  {
    std::ofstream out(dir / "report.gp");
    if (!out) return Status::Error("cannot write " + (dir / "report.gp").string());
    out << gp;
  }
  // The page.
  std::ofstream html(files.html);
  if (!html) return Status::Error("cannot write " + files.html);
  html << "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>" << htmlEscape(options.title)
       << "</title>\n<style>body{font-family:sans-serif;max-width:1100px;margin:auto}"
          "table{border-collapse:collapse}td,th{border:1px solid #aaa;padding:2px 6px;text-align:right}"
          "img{max-width:100%}</style></head><body>\n<h1>"
       << htmlEscape(options.title) << "</h1>\n<p>Log: <code>" << htmlEscape(options.source) << "</code> — "
       << data.events << " events: " << data.estimator.size() << " INS_STATE, " << data.device.size()
       << " VN200_INS, " << data.truth.size() << " SIM_TRUTH, " << data.heave.size() << " HEAVE, "
       << data.status.size() << " VN200_STATUS, " << data.calibration.size() << " CALIBRATION.</p>\n";
  if (!files.accuracy.empty()) {
    html << "<h2>Accuracy against SIM_TRUTH</h2>\n<pre>" << htmlEscape(formatAccuracyTable(files.accuracy))
         << "</pre>\n";
  } else {
    html << "<p>No SIM_TRUTH in the log: no errors to show (a real vehicle has no truth).</p>\n";
  }
  for (const std::string& p : files.plots) {
    const std::string name = fs::path(p).filename().string();
    html << "<h2>" << htmlEscape(fs::path(p).stem().string()) << "</h2>\n<img src=\"" << name << "\" alt=\"" << name
         << "\">\n";
  }
  if (!data.calibration.empty()) {
    const char* kinds[3] = {"magnetometer", "accelerometer", "gyro"};
    const char* verdicts[3] = {"ACCEPT", "MARGINAL", "REJECT"};
    html << "<h2>Calibration results (CALIBRATION)</h2>\n<table><tr><th>kind</th><th>register</th><th>C</th>"
            "<th>B</th><th>samples</th><th>RMS before</th><th>RMS after</th><th>coverage</th><th>verdict</th>"
            "<th>reason</th></tr>\n";
    for (const CalibrationSample& c : data.calibration) {
      char buf[512];
      std::snprintf(buf, sizeof buf,
                    "[%.4f %.4f %.4f; %.4f %.4f %.4f; %.4f %.4f %.4f]</td><td>[%.4f %.4f %.4f]</td><td>%d</td>"
                    "<td>%.4g</td><td>%.4g</td><td>%.2f",
                    c.c[0][0], c.c[0][1], c.c[0][2], c.c[1][0], c.c[1][1], c.c[1][2], c.c[2][0], c.c[2][1],
                    c.c[2][2], c.b[0], c.b[1], c.b[2], c.n_samples, c.residual_rms_before, c.residual_rms_after,
                    c.coverage);
      html << "<tr><td>" << (c.kind >= 0 && c.kind < 3 ? kinds[c.kind] : "?") << "</td><td>" << c.register_id
           << "</td><td>" << buf << "</td><td>" << (c.verdict >= 0 && c.verdict < 3 ? verdicts[c.verdict] : "?")
           << "</td><td style=\"text-align:left\">" << htmlEscape(c.reason) << "</td></tr>\n";
    }
    html << "</table>\n";
    if (auto check = checkMagCalibration(data)) html << "<p>" << htmlEscape(check->summary) << "</p>\n";
  }
  if (!data.status.empty())
    html << "<h2>Driver counters (the last VN200_STATUS)</h2>\n<p><code>"
         << htmlEscape(formatDriverCounters(data.status.back())) << "</code></p>\n";
  if (!data.status.empty() && !data.status.back().last_error.empty())
    html << "<p>Driver's last error: <code>" << htmlEscape(data.status.back().last_error) << "</code></p>\n";
  html << "</body></html>\n";
  if (!html) return Status::Error("cannot write " + files.html);
  return files;
}

// How a std::system() of gnuplot ended, when not with exit status 0.
std::string gnuplotFailure(int rc) {
  if (rc == -1) return "could not be started (" + std::string(std::strerror(errno)) + ")";
  if (WIFSIGNALED(rc)) return "was killed by signal " + std::to_string(WTERMSIG(rc));
  if (WIFEXITED(rc) && WEXITSTATUS(rc) == 127) return "was not found (the shell's exit status 127)";
  return "failed with exit status " + std::to_string(WIFEXITED(rc) ? WEXITSTATUS(rc) : rc);
}

}  // namespace

Result<ReportFiles> writeReport(const LogData& data, const ReportOptions& options) {
  auto folder = ReportFolder::create(options.out_dir);
  if (!folder) return folder.status();
  const fs::path dir(folder->partialPath());
  std::error_code ec;
  const bool replacing = fs::exists(folder->path(), ec);
  auto files = writeFiles(data, options, dir);
  if (!files) return files.status();  // the partial folder goes with `folder`
  // gnuplot's messages when it fails: beside the report folder, as the
  // partial folder they were written in is removed.
  const std::string failed_log = folder->path() + ".gnuplot.log";
  if (!files->plots.empty()) {
    const std::string cmd = "cd " + shellQuote(dir.string()) + " && " + shellQuote(options.gnuplot) +
                            " report.gp >gnuplot.log 2>&1";
    const int rc = std::system(cmd.c_str());
    if (rc != 0) {
      fs::rename(dir / "gnuplot.log", failed_log, ec);
      return Status::Error("gnuplot (" + options.gnuplot + ") " + gnuplotFailure(rc) + " drawing the plots" +
                           (ec ? std::string() : "; its messages are in " + failed_log) + "; " +
                           (replacing ? "the previous report in " + folder->path() + " is kept as it was"
                                      : "no report folder " + folder->path() + " was written") +
                           ": install gnuplot (apt-get install gnuplot-nox) or give --gnuplot PROGRAM");
    }
  }
  if (Status committed = folder->commit(); !committed) return committed;
  fs::remove(failed_log, ec);  // an earlier failure's log would now mislead
  const fs::path out(folder->path());
  files->html = (out / "index.html").string();
  for (std::string& png : files->plots) png = (out / png).string();
  return files;
}

}  // namespace vn::report
