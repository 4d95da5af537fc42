// The motion constraint of a wheeled land vehicle (Shin 2001, 5.3; KF-GINS's
// non-holonomic constraint): a car does not slide sideways or leave the road,
// so the velocity of the IMU resolved in the body frame has near-zero lateral
// (y) and vertical (z) components.  Used as a pseudo-measurement it bounds the
// cross-track velocity error -- and with it the heading and tilt drift --
// while GNSS is out.  It assumes the body axes are the vehicle's (register 26
// / mounting aligned) and the IMU near the rear axle; a lever arm to the axle
// shows up as lateral velocity in turns, which the sigma must cover.
// Conventions in ins_state.h; dz = predicted - measured = H dx + v.
#pragma once
#include "vn/nav/gnss_update.h"
#include "vn/nav/ins_state.h"

namespace vn::nav {

// Body-frame lateral and vertical velocity measured as zero, with 1-sigma
// sigma_lateral / sigma_vertical (m/s) for the slip and suspension motion.
Measurement<2> landVehicleMeasurement(const InsState& state, double sigma_lateral, double sigma_vertical);

}  // namespace vn::nav
