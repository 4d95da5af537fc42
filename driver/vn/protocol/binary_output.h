// The typed contents of a binary output packet (manual 4.4-4.9) and its
// decoding from / encoding to the exact bytes the device sends.
//
// Members are grouped by quantity, not by output group: a quantity that
// group 1 (Common) repeats from its own group lands in the same member
// whichever group carried it (group-1 Ypr and group-5 YawPitchRoll both fill
// attitude.ypr).  `present` records the fields the packet carried, per group
// as in the header; `quantities()` folds group-1 fields onto their own groups.
//
// Units and frames are the manual's: SI, angles in degrees (attitude, delta
// theta, lat/lon) except angular rates (rad/s); magnetic field in Gauss,
// pressure in kPa, temperature in deg C; body frame X forward / Y right /
// Z down; NED local frame; times in ns as uint64 where the device sends
// integers.  Vectors are Eigen fixed-size types in the manual's component
// order.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstddef>
#include <cstdint>
#include <span>

#include "vn/protocol/binary_layout.h"
#include "vn/protocol/binary_types.h"
#include "vn/protocol/status.h"

namespace vn::protocol::binary {

struct TimeOutputs {
  std::uint64_t startup_ns = 0;   // since startup (MCU oscillator)
  std::uint64_t gps_ns = 0;       // absolute GPS time since the 1980 epoch
  std::uint64_t gps_tow_ns = 0;   // since the start of the GPS week
  std::uint16_t gps_week = 0;
  std::uint64_t sync_in_ns = 0;   // since the last SyncIn trigger
  std::uint64_t gps_pps_ns = 0;   // since the last GPS PPS
  TimeUtc utc;
  std::uint32_t sync_in_count = 0;
  std::uint32_t sync_out_count = 0;
  TimeStatus status;
};

struct ImuOutputs {
  ImuStatus status;
  Eigen::Vector3f uncomp_mag = Eigen::Vector3f::Zero();    // Gauss, body; no hard/soft-iron estimate
  Eigen::Vector3f uncomp_accel = Eigen::Vector3f::Zero();  // m/s^2, body; no filter bias
  Eigen::Vector3f uncomp_gyro = Eigen::Vector3f::Zero();   // rad/s, body; no filter bias
  float temperature = 0;                                    // deg C
  float pressure = 0;                                       // kPa, absolute
  float delta_time = 0;                                     // s, the interval of delta_theta and delta_vel
  Eigen::Vector3f delta_theta = Eigen::Vector3f::Zero();   // deg, frame per register 82
  Eigen::Vector3f delta_vel = Eigen::Vector3f::Zero();     // m/s, frame per register 82
  Eigen::Vector3f mag = Eigen::Vector3f::Zero();           // Gauss, body, fully compensated
  Eigen::Vector3f accel = Eigen::Vector3f::Zero();         // m/s^2, body, with gravity, compensated
  Eigen::Vector3f angular_rate = Eigen::Vector3f::Zero();  // rad/s, body, compensated
};

struct GnssOutputs {
  TimeUtc utc;
  std::uint64_t tow_ns = 0;
  std::uint16_t week = 0;
  std::uint8_t num_sats = 0;
  GnssFix fix = GnssFix::kNoFix;
  Eigen::Vector3d pos_lla = Eigen::Vector3d::Zero();   // deg, deg, m above the ellipsoid
  Eigen::Vector3d pos_ecef = Eigen::Vector3d::Zero();  // m
  Eigen::Vector3f vel_ned = Eigen::Vector3f::Zero();   // m/s
  Eigen::Vector3f vel_ecef = Eigen::Vector3f::Zero();  // m/s
  Eigen::Vector3f pos_u = Eigen::Vector3f::Zero();     // m, 1 sigma, N E D
  float vel_u = 0;                                      // m/s, 1 sigma
  float time_u = 0;                                     // s, 1 sigma
  TimeInfo time_info;
  Dop dop;
  SatInfo sat_info;  // elements [0, num_sats) are meaningful
  RawMeas raw_meas;  // elements [0, num_sats) are meaningful
};

struct AttitudeOutputs {
  Eigen::Vector3f ypr = Eigen::Vector3f::Zero();  // deg, 3-2-1 yaw pitch roll of body w.r.t. NED
  // Body w.r.t. NED.  Eigen stores x, y, z, w: the manual's order, scalar last.
  Eigen::Quaternionf quaternion = Eigen::Quaternionf::Identity();
  // Maps NED vectors into the body frame (v_body = dcm * v_ned); the wire
  // order is column major, as Eigen stores it.
  Eigen::Matrix3f dcm = Eigen::Matrix3f::Identity();
  Eigen::Vector3f mag_ned = Eigen::Vector3f::Zero();            // Gauss
  Eigen::Vector3f accel_ned = Eigen::Vector3f::Zero();          // m/s^2, with gravity
  Eigen::Vector3f linear_accel_body = Eigen::Vector3f::Zero();  // m/s^2, gravity removed
  Eigen::Vector3f linear_accel_ned = Eigen::Vector3f::Zero();   // m/s^2, gravity removed
  Eigen::Vector3f ypr_u = Eigen::Vector3f::Zero();              // deg, 1 sigma
  Heave heave;
};

struct InsOutputs {
  InsStatus status;
  Eigen::Vector3d pos_lla = Eigen::Vector3d::Zero();            // deg, deg, m
  Eigen::Vector3d pos_ecef = Eigen::Vector3d::Zero();           // m
  Eigen::Vector3f vel_body = Eigen::Vector3f::Zero();           // m/s
  Eigen::Vector3f vel_ned = Eigen::Vector3f::Zero();            // m/s
  Eigen::Vector3f vel_ecef = Eigen::Vector3f::Zero();           // m/s
  Eigen::Vector3f mag_ecef = Eigen::Vector3f::Zero();           // Gauss
  Eigen::Vector3f accel_ecef = Eigen::Vector3f::Zero();         // m/s^2, with gravity
  Eigen::Vector3f linear_accel_ecef = Eigen::Vector3f::Zero();  // m/s^2, gravity removed
  float pos_u = 0;                                               // m, 1 sigma
  float vel_u = 0;                                               // m/s, 1 sigma
};

// Every output quantity of the VN-200.  Large (the satellite arrays are
// fixed capacity, about 11 KB): keep one per stream and decode into it.
struct BinaryOutput {
  OutputSelection present;  // the fields the last decoded packet carried
  TimeOutputs time;
  ImuOutputs imu;
  GnssOutputs gnss;
  AttitudeOutputs attitude;
  InsOutputs ins;

  // `present` with every group-1 field replaced by the field(s) of its own
  // group that carry the same quantity (see commonEquivalent).
  OutputSelection quantities() const;
};

// The own-group fields that carry the same quantities as group-1 field
// `common_bit` (Imu -> UncompAccel + UncompGyro, MagPres -> Mag + Temp + Pres,
// DeltaThetaVel -> DeltaTheta + DeltaVel, Position -> INS PosLla, ...).
// Empty for a reserved bit.
OutputSelection commonEquivalent(int common_bit);

// Bytes of the whole packet (sync, header, payload, CRC) for `selection`,
// with `elements` satellites in each of SatInfo and RawMeas.
std::size_t packetSize(const OutputSelection& selection, int elements = 0);

// Checks sync byte, header (reserved groups/fields), that `packet` is exactly
// as long as its header and element counts say, and the CRC, then decodes
// every field.  A quantity carried twice (group 1 and its own group) takes
// the own group's copy, which comes later.  On error `out` is unchanged (short of a decoder that
// disagrees with the size table, which is reported as such).  Members of fields the packet
// does not carry keep their previous values.  Never allocates on success and
// never reads outside `packet`.
Status decodePacket(std::span<const std::uint8_t> packet, BinaryOutput& out);

// decodePacket's last step alone, for a packet already framed and verified:
// `packet` is the whole packet (sync byte through CRC) whose length and CRC
// were checked against `header` (StreamParser's Message::header), so neither
// is scanned a second time.  Decodes every field as decodePacket does; a
// `header` that does not fit `packet` is refused (the payload reader checks
// every bound), never read past.  Never allocates on success.
Status decodeVerifiedPacket(std::span<const std::uint8_t> packet, const HeaderInfo& header, BinaryOutput& out);

// Writes the packet the device would send for `selection` with the values of
// `values` (sync, header, payload in group and bit order, CRC); the element
// counts of SatInfo/RawMeas come from values.gnss.sat_info/raw_meas.num_sats.
// Returns the packet length, or an error if the selection is invalid or `out`
// is too small.
Result<std::size_t> encodePacket(const OutputSelection& selection, const BinaryOutput& values,
                                 std::span<std::uint8_t> out);

}  // namespace vn::protocol::binary
