// Barometric height aiding: static pressure -> pressure altitude by the
// standard atmosphere (ICAO ISA / US 1976, troposphere and lower
// stratosphere), compared with the INS height plus the barometer bias state,
// which absorbs the geoid undulation, the weather and the sensor offset.
#pragma once
#include "vn/nav/gnss_update.h"
#include "vn/nav/ins_state.h"

namespace vn::nav {

// Pressure altitude (m) of a static pressure (kPa); -500 m .. 20 km.
double pressureAltitude(double pressure_kpa);

// dz = (h + baro_bias) - h_baro.
Measurement<1> baroMeasurement(const InsState& state, double pressure_altitude, double sigma);

}  // namespace vn::nav
