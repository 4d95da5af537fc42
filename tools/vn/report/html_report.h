// One HTML page for a recorded log: gnuplot PNG plots of the trajectory,
// attitude, velocities, errors against the truth with the solutions' own
// 1-sigma, heave, driver health, and the calibration results as a table.
#pragma once
#include <string>
#include <vector>

#include "vn/report/accuracy.h"
#include "vn/report/log_data.h"

namespace vn::report {

struct ReportOptions {
  std::string out_dir;             // index.html, *.png, *.csv, report.gp; new, empty or a previous report (report_folder.h)
  std::string title = "vnstack report";
  std::string source;              // shown on the page, e.g. the log path
  std::string gnuplot = "gnuplot"; // the gnuplot program (pngcairo or png terminal)
};

struct ReportFiles {
  std::string html;                  // out_dir/index.html
  std::vector<std::string> plots;    // the PNGs written
  std::vector<Accuracy> accuracy;    // one row per solution with truth to compare against
};

// The accuracy rows for the solutions in `data` that the truth covers.
std::vector<Accuracy> accuracyRows(const LogData& data);

// Writes the page, whole or not at all: built beside out_dir and renamed onto
// it when gnuplot has drawn every plot (report_folder.h).  `data` should be
// sorted (sortByTime).  Fails naming the file that could not be written, an
// out_dir that is neither new, empty nor a previous report, or the gnuplot
// run that failed - its messages then kept in out_dir + ".gnuplot.log" (the
// folder they were written in is removed), out_dir left as it was.
Result<ReportFiles> writeReport(const LogData& data, const ReportOptions& options);

}  // namespace vn::report
