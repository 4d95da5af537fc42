// The enumeration constants inside the message types against the manual's
// tables (expected values are written from the manual's bit offsets and
// value tables, not copied from the .lcm files).
#include <gtest/gtest.h>

#include <set>

#include "lcm_source.h"

#include "vn/device_time_t.hpp"
#include "vn/gnss_raw_sat_t.hpp"
#include "vn/gnss_sat_t.hpp"
#include "vn/gnss_t.hpp"
#include "vn/imu_t.hpp"
#include "vn/ins_state_t.hpp"
#include "vn/ins_t.hpp"
#include "vn/reg_reply_t.hpp"
#include "vn/reg_request_t.hpp"
#include "vn/status_t.hpp"
#include "vn/protocol/binary_layout.h"
#include "vn/protocol/error_code.h"

namespace {

// EXPECT_EQ binds the constants to references: this file linking checks they
// are defined (lcm-gen --cpp-std c++11 makes them static constexpr).
constexpr int bit(int offset) { return 1 << offset; }

// Register 63 INS Status: Mode is 2 bits at offset 0, GNSSFix 1 bit at 2,
// Error 4 bits at 3 whose own bits are 0 reserved, 1 IMU, 2 Mag/Pres, 3 GNSS.
template <class T>
void expectInsStatusBits() {
  EXPECT_EQ(T::INS_MODE_MASK, 0b11);
  EXPECT_EQ(T::INS_MODE_NOT_TRACKING, 0);
  EXPECT_EQ(T::INS_MODE_ALIGNING, 1);
  EXPECT_EQ(T::INS_MODE_TRACKING, 2);
  EXPECT_EQ(T::INS_MODE_LOSS_OF_GNSS, 3);
  EXPECT_EQ(T::INS_GNSS_FIX, bit(2));
  EXPECT_EQ(T::INS_ERROR_MASK, 0b1111 << 3);
  EXPECT_EQ(T::INS_ERROR_IMU, bit(3 + 1));
  EXPECT_EQ(T::INS_ERROR_MAG_PRES, bit(3 + 2));
  EXPECT_EQ(T::INS_ERROR_GNSS, bit(3 + 3));
}

TEST(ManualConstants, InsStatusWordOfRegister63) {
  expectInsStatusBits<vn::ins_t>();
  expectInsStatusBits<vn::ins_state_t>();  // INS_STATE carries the same word
}

TEST(ManualConstants, TimeStatusAndTimeInfoBits) {
  // 4.5.10 and 4.7.13: timeOk bit 0, dateOk bit 1, utcTimeValid bit 2.
  EXPECT_EQ(vn::device_time_t::TIME_STATUS_TIME_OK, bit(0));
  EXPECT_EQ(vn::device_time_t::TIME_STATUS_DATE_OK, bit(1));
  EXPECT_EQ(vn::device_time_t::TIME_STATUS_UTC_VALID, bit(2));
  EXPECT_EQ(vn::gnss_t::TIME_INFO_TIME_OK, bit(0));
  EXPECT_EQ(vn::gnss_t::TIME_INFO_DATE_OK, bit(1));
  EXPECT_EQ(vn::gnss_t::TIME_INFO_UTC_VALID, bit(2));
}

TEST(ManualConstants, GnssFixTable1) {
  EXPECT_EQ(vn::gnss_t::FIX_NONE, 0);
  EXPECT_EQ(vn::gnss_t::FIX_TIME_ONLY, 1);
  EXPECT_EQ(vn::gnss_t::FIX_2D, 2);
  EXPECT_EQ(vn::gnss_t::FIX_3D, 3);
  EXPECT_EQ(vn::gnss_t::FIX_SBAS, 4);
}

template <class T>
void expectSysTable8() {
  EXPECT_EQ(T::SYS_GPS, 0);
  EXPECT_EQ(T::SYS_SBAS, 1);
  EXPECT_EQ(T::SYS_GALILEO, 2);
  EXPECT_EQ(T::SYS_BEIDOU, 3);
  EXPECT_EQ(T::SYS_IMES, 4);
  EXPECT_EQ(T::SYS_QZSS, 5);
  EXPECT_EQ(T::SYS_GLONASS, 6);
}

TEST(ManualConstants, SatInfoTables4And5) {
  expectSysTable8<vn::gnss_sat_t>();
  EXPECT_EQ(vn::gnss_sat_t::FLAG_HEALTHY, bit(0));
  EXPECT_EQ(vn::gnss_sat_t::FLAG_ALMANAC, bit(1));
  EXPECT_EQ(vn::gnss_sat_t::FLAG_EPHEMERIS, bit(2));
  EXPECT_EQ(vn::gnss_sat_t::FLAG_DIFFERENTIAL, bit(3));
  EXPECT_EQ(vn::gnss_sat_t::FLAG_USED_FOR_NAV, bit(4));
  EXPECT_EQ(vn::gnss_sat_t::FLAG_AZ_EL_VALID, bit(5));
  EXPECT_EQ(vn::gnss_sat_t::QUALITY_NO_SIGNAL, 0);
  EXPECT_EQ(vn::gnss_sat_t::QUALITY_SEARCHING, 1);
  EXPECT_EQ(vn::gnss_sat_t::QUALITY_ACQUIRED, 2);
  EXPECT_EQ(vn::gnss_sat_t::QUALITY_UNSTABLE, 3);
  EXPECT_EQ(vn::gnss_sat_t::QUALITY_CODE_LOCKED, 4);
  EXPECT_EQ(vn::gnss_sat_t::QUALITY_CODE_CARRIER_LOCKED, 5);
}

TEST(ManualConstants, RawMeasTables8To11) {
  expectSysTable8<vn::gnss_raw_sat_t>();
  EXPECT_EQ(vn::gnss_raw_sat_t::FREQ_RX_CHANNEL, 0);
  EXPECT_EQ(vn::gnss_raw_sat_t::FREQ_L1, 1);
  EXPECT_EQ(vn::gnss_raw_sat_t::FREQ_L2, 2);
  EXPECT_EQ(vn::gnss_raw_sat_t::FREQ_L5, 3);
  EXPECT_EQ(vn::gnss_raw_sat_t::FREQ_E6, 4);
  EXPECT_EQ(vn::gnss_raw_sat_t::FREQ_E5B, 5);
  EXPECT_EQ(vn::gnss_raw_sat_t::FREQ_E5AB, 6);
  EXPECT_EQ(vn::gnss_raw_sat_t::CHAN_P, 0);
  EXPECT_EQ(vn::gnss_raw_sat_t::CHAN_CA, 1);
  EXPECT_EQ(vn::gnss_raw_sat_t::CHAN_I, 8);
  EXPECT_EQ(vn::gnss_raw_sat_t::CHAN_Q, 9);
  EXPECT_EQ(vn::gnss_raw_sat_t::CHAN_COMBINED, 12);
  EXPECT_EQ(vn::gnss_raw_sat_t::CHAN_ABC, 14);
  EXPECT_EQ(vn::gnss_raw_sat_t::FLAG_SEARCHING, bit(0));
  EXPECT_EQ(vn::gnss_raw_sat_t::FLAG_TRACKING, bit(1));
  EXPECT_EQ(vn::gnss_raw_sat_t::FLAG_TIME_VALID, bit(2));
  EXPECT_EQ(vn::gnss_raw_sat_t::FLAG_CODE_LOCK, bit(3));
  EXPECT_EQ(vn::gnss_raw_sat_t::FLAG_PHASE_LOCK, bit(4));
  EXPECT_EQ(vn::gnss_raw_sat_t::FLAG_PHASE_HALF_AMBIGUITY, bit(5));
  EXPECT_EQ(vn::gnss_raw_sat_t::FLAG_PHASE_HALF_SUB, bit(6));
  EXPECT_EQ(vn::gnss_raw_sat_t::FLAG_PHASE_SLIP, bit(7));
  EXPECT_EQ(vn::gnss_raw_sat_t::FLAG_PSEUDORANGE_SMOOTHED, bit(8));
}

TEST(ManualConstants, SatRawElementTypesMakeItsSize) {
  // 4.7.16 prints the SatRaw offsets shifted by one column; its types
  // sys u8, svId u8, freq u8, chan u8, slot s8, cno u8, flags u16, pr double,
  // cp double, dp float give 28 bytes, the size "12 + N x 28" states, so the
  // types are right and flags is at 6-7, pr 8-15, cp 16-23, dp 24-27.
  const auto* raw = vn::protocol::binary::fieldInfo(vn::protocol::binary::Group::kGnss,
                                                    vn::protocol::binary::gnss::kRawMeas);
  ASSERT_NE(raw, nullptr);
  EXPECT_EQ(6 * 1 + 2 + 8 + 8 + 4, raw->element_size);
  // SatInfo: sys s8, svId u8, flags u8, cno u8, qi u8, el s8, az s16.
  const auto* info = vn::protocol::binary::fieldInfo(vn::protocol::binary::Group::kGnss,
                                                     vn::protocol::binary::gnss::kSatInfo);
  ASSERT_NE(info, nullptr);
  EXPECT_EQ(6 * 1 + 2, info->element_size);
}

TEST(ManualConstants, DeltaFrameIsRegister82IntegrationFrame) {
  EXPECT_EQ(vn::imu_t::DELTA_FRAME_BODY, 0);
  EXPECT_EQ(vn::imu_t::DELTA_FRAME_NED, 1);
  EXPECT_EQ(vn::imu_t::DELTA_FRAME_ECEF, 2);
  EXPECT_LT(vn::imu_t::DELTA_FRAME_UNKNOWN, 0);  // outside the register's values
}

TEST(ManualConstants, ReplyErrorCodesAreTheDevicesSection37) {
  using vn::protocol::ErrorCode;
  using R = vn::reg_reply_t;
  const std::pair<int, ErrorCode> pairs[] = {
      {R::ERROR_HARD_FAULT, ErrorCode::kHardFault},
      {R::ERROR_SERIAL_BUFFER_OVERFLOW, ErrorCode::kSerialBufferOverflow},
      {R::ERROR_INVALID_CHECKSUM, ErrorCode::kInvalidChecksum},
      {R::ERROR_INVALID_COMMAND, ErrorCode::kInvalidCommand},
      {R::ERROR_NOT_ENOUGH_PARAMETERS, ErrorCode::kNotEnoughParameters},
      {R::ERROR_TOO_MANY_PARAMETERS, ErrorCode::kTooManyParameters},
      {R::ERROR_INVALID_PARAMETER, ErrorCode::kInvalidParameter},
      {R::ERROR_INVALID_REGISTER, ErrorCode::kInvalidRegister},
      {R::ERROR_UNAUTHORIZED_ACCESS, ErrorCode::kUnauthorizedAccess},
      {R::ERROR_WATCHDOG_RESET, ErrorCode::kWatchdogReset},
      {R::ERROR_OUTPUT_BUFFER_OVERFLOW, ErrorCode::kOutputBufferOverflow},
      {R::ERROR_INSUFFICIENT_BAUD_RATE, ErrorCode::kInsufficientBaudRate},
      {R::ERROR_ERROR_BUFFER_OVERFLOW, ErrorCode::kErrorBufferOverflow},
  };
  for (const auto& [constant, code] : pairs) {
    EXPECT_EQ(constant, static_cast<int>(code)) << vn::protocol::errorName(code);
    // Every code the reply can carry has a name the driver can put in error_name.
    EXPECT_NE(vn::protocol::errorName(static_cast<std::uint8_t>(constant)), "Unknown Error") << constant;
  }
  EXPECT_EQ(R::ERROR_NONE, 0);
  EXPECT_FALSE(vn::protocol::errorCodeFromNumber(R::ERROR_NONE).has_value());
}

TEST(ManualConstants, EnumerationsAreDistinct) {
  using Q = vn::reg_request_t;
  std::set<int> ops = {Q::OP_READ, Q::OP_WRITE, Q::OP_WRITE_SETTINGS, Q::OP_RESET, Q::OP_RESTORE_FACTORY,
                       Q::OP_KNOWN_MAG_DISTURBANCE, Q::OP_KNOWN_ACCEL_DISTURBANCE, Q::OP_SET_GYRO_BIAS,
                       Q::OP_SET_FILTER_BIAS, Q::OP_ASYNC_PAUSE, Q::OP_BINARY_POLL, Q::OP_RAW};
  EXPECT_EQ(ops.size(), 12u);
  using R = vn::reg_reply_t;
  std::set<int> results = {R::RESULT_OK, R::RESULT_DEVICE_ERROR, R::RESULT_TIMEOUT, R::RESULT_NOT_CONNECTED,
                           R::RESULT_INVALID_REQUEST, R::RESULT_BAD_RESPONSE};
  EXPECT_EQ(results.size(), 6u);
  EXPECT_EQ(R::RESULT_OK, 0);  // a zero-initialized reply must not claim a device error
  using S = vn::status_t;
  std::set<int> links = {S::LINK_DISCONNECTED, S::LINK_CONNECTING, S::LINK_CONFIGURING, S::LINK_STREAMING,
                         S::LINK_STALLED};
  EXPECT_EQ(links.size(), 5u);
}

TEST(ManualConstants, AreInt8OrInt16SoTheyAreConstexpr) {
  // int32_t/int64_t constants would come out of lcm-gen as unnamed enums or
  // undefined statics (see lcmtypes/CMakeLists.txt).
  int constants = 0;
  for (const auto& [name, s] : vn::test::parseAllLcm()) {
    for (const auto& [constant, type] : s.constant_types) {
      ++constants;
      EXPECT_TRUE(type == "int8_t" || type == "int16_t") << name << "::" << constant << " is " << type;
    }
  }
  EXPECT_GT(constants, 80);
}

TEST(ManualConstants, AssignToTheirNarrowMembersWithoutWarnings) {
  // Built with -Wconversion -Werror: the int32 constants fit the int8/int16
  // members they are meant for without a cast.
  vn::status_t status{};
  status.link_state = vn::status_t::LINK_STALLED;
  vn::reg_request_t request{};
  request.op = vn::reg_request_t::OP_RAW;
  vn::gnss_sat_t sat{};
  sat.flags = vn::gnss_sat_t::FLAG_HEALTHY | vn::gnss_sat_t::FLAG_AZ_EL_VALID;
  vn::device_time_t time{};
  time.time_status = vn::device_time_t::TIME_STATUS_TIME_OK;
  EXPECT_EQ(status.link_state, 4);
  EXPECT_EQ(request.op, 11);
  EXPECT_EQ(sat.flags, 0x21);
  EXPECT_EQ(time.time_status, 1);
}

}  // namespace
