// `flight`: a light aircraft (60 m/s class).  Take-off roll, rotation and
// climb, then a seeded random sequence of coordinated banked turns (both
// ways), cruise legs, descents and climbs, for the whole duration.  In a
// coordinated turn bank = atan(V yaw_rate / g); pitch = flight-path angle +
// angle of attack; the velocity follows heading and flight-path angle.
#pragma once

#include <memory>

#include "vn/sim/scenario.h"

namespace vn::sim {

struct FlightOptions {
  double heading_deg = 0.0;        // runway heading
  double rotation_speed = 35.0;    // m/s, lift-off
  double cruise_speed = 60.0;      // m/s
  double climb_angle_deg = 6.0;    // flight-path angle in climbs
  double descent_angle_deg = 3.0;  // flight-path angle in descents (positive number)
  double max_bank_deg = 30.0;      // coordinated turns use 15 deg .. this
  double cruise_height = 800.0;    // m above the start height after the first climb
  double angle_of_attack_deg = 3.0;
};

std::shared_ptr<const Motion> makeFlightMotion(const ScenarioOptions& options,
                                               const FlightOptions& flight_options = {});

}  // namespace vn::sim
