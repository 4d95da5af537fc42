// `drive`: a car on roads.  A seeded random route of accelerations, cruising,
// left and right turns, stops and hills, generated for the whole duration.
// Turns happen at constant speed with |lateral acceleration| <= the limit;
// speed transitions are cycloidal (peak acceleration <= max_acceleration).
// The body pitches with the road and squats under acceleration, rolls
// outward in turns, and vibrates with the speed.  No sideslip: the velocity
// follows heading and road grade.
#pragma once

#include <memory>

#include "vn/sim/scenario.h"

namespace vn::sim {

struct DriveOptions {
  double heading_deg = 0.0;          // initial heading
  double max_speed = 25.0;           // m/s
  double max_lateral_accel = 3.5;    // m/s^2 (< 4: a normal driver)
  double max_acceleration = 3.0;     // m/s^2, peak longitudinal, both signs
  double max_yaw_rate_deg = 30.0;    // deg/s, tight corners at low speed
  double max_grade_deg = 4.0;        // road pitch of hills
  double roll_per_lateral_accel_deg = 0.6;   // deg per m/s^2, body roll outward
  double pitch_per_accel_deg = 0.3;          // deg per m/s^2, nose up when accelerating
  double vibration_scale = 1.0;      // 0 turns the vibration off; 1 = 0.05 deg, 0.1 mm at full speed
};

std::shared_ptr<const Motion> makeDriveMotion(const ScenarioOptions& options,
                                              const DriveOptions& drive_options = {});

}  // namespace vn::sim
