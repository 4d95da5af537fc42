// `calibration`: the unit on a table, rotated about its own centre (no
// translation).  Blocks of static holds in 14 distinct attitudes (the six
// faces up/down and the eight body diagonals up: gravity along +-X, +-Y,
// +-Z and (+-1, +-1, +-1)/sqrt 3 in body axes, at varied headings), for
// multi-position accelerometer/gyro calibration, alternate with slow
// tumbling blocks that sweep the field direction over the whole sphere, for
// hard/soft-iron magnetometer fits.
#pragma once

#include <memory>

#include "vn/sim/scenario.h"

namespace vn::sim {

struct CalibrationOptions {
  double hold_time = 5.0;     // s per static attitude (>= 3 s)
  double move_time = 3.0;     // s between attitudes
  double tumble_time = 60.0;  // s per tumbling block
  double tumble_rate_deg = 12.0;  // deg/s, typical rotation rate while tumbling
};

std::shared_ptr<const Motion> makeCalibrationMotion(const ScenarioOptions& options,
                                                    const CalibrationOptions& calibration_options = {});

// The static attitudes of one hold block (yaw, pitch, roll in degrees, 3-2-1)
// before the per-block heading offset, for tests and documentation.
inline constexpr double kCalibrationAttitudes[14][3] = {
    {0, 0, 0},       {0, 0, 180},     {0, 0, 90},      {0, 0, -90},   {0, 90, 0},
    {0, -90, 0},     {0, 35.26439, 45}, {0, 35.26439, 135}, {0, 35.26439, -45},
    {0, 35.26439, -135}, {0, -35.26439, 45}, {0, -35.26439, 135}, {0, -35.26439, -45},
    {0, -35.26439, -135}};

}  // namespace vn::sim
