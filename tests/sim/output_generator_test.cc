#include "vn/sim/output_generator.h"

#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

#include "sim_test_snapshot.h"
#include "vn/protocol/async_ascii.h"
#include "vn/protocol/binary_layout.h"
#include "vn/protocol/register_value.h"

namespace vn::sim {
namespace {

namespace ascii = protocol::ascii;
namespace bin = protocol::binary;
using testing::makeSnapshot;

constexpr SerialPort P1 = SerialPort::kOne;
constexpr SerialPort P2 = SerialPort::kTwo;

void write(RegisterFile& regs, int id, const std::string& params, SerialPort port = P1) {
  auto r = regs.write(id, params, port);
  ASSERT_TRUE(r.ok()) << id << "," << params << ": " << r.message();
}

// Registers with every async output off (factory default sends INS at 40 Hz).
std::unique_ptr<RegisterFile> quietRegisters() {
  auto regs = std::make_unique<RegisterFile>();
  write(*regs, 6, "0", P1);
  write(*regs, 6, "0", P2);
  return regs;
}

// Binary output n with an explicit configuration (set, not write: the
// Insufficient Baud Rate check is the command processor's business).
void setBinary(RegisterFile& regs, int n, std::uint16_t mode, std::uint16_t divisor,
               const bin::OutputSelection& selection) {
  const auto* spec = protocol::findRegister(74 + n);
  regs.set(protocol::binaryOutputValue(*spec, bin::BinaryOutputConfig{mode, divisor, selection}));
}

std::vector<std::string> lines(std::string_view text) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (start < text.size()) {
    const std::size_t end = text.find("\r\n", start);
    if (end == std::string_view::npos) {
      out.emplace_back(text.substr(start));
      break;
    }
    out.emplace_back(text.substr(start, end + 2 - start));
    start = end + 2;
  }
  return out;
}

// Splits a port's bytes into binary packets (the port must carry binary only).
std::vector<std::vector<std::uint8_t>> packets(std::span<const std::uint8_t> bytes) {
  std::vector<std::vector<std::uint8_t>> out;
  while (!bytes.empty()) {
    const auto scan = bin::scanPacket(bytes);
    if (scan.state != bin::Scan::kComplete) {
      ADD_FAILURE() << "not a whole packet at a packet boundary";
      break;
    }
    out.emplace_back(bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(scan.length));
    bytes = bytes.subspan(scan.length);
  }
  return out;
}

struct Fixture {
  std::unique_ptr<DeviceSnapshot> snapshot = makeSnapshot();
  std::unique_ptr<RegisterFile> regs = quietRegisters();
  std::unique_ptr<PortOutputs> out = std::make_unique<PortOutputs>();
  std::unique_ptr<OutputGenerator> gen = std::make_unique<OutputGenerator>();

  void run(std::int64_t ticks, std::int64_t first = 0) {
    for (std::int64_t t = first; t < first + ticks; ++t) {
      snapshot->tick = t;
      gen->tick(*snapshot, *regs, *out);
    }
  }
  std::string_view text(SerialPort p) const { return out->port(p).text(); }
};

std::size_t countLines(std::string_view text) {
  std::size_t n = 0;
  for (char c : text) n += c == '$' ? 1 : 0;
  return n;
}

// --- rates ------------------------------------------------------------------

TEST(OutputGenerator, AsyncAsciiRateIsRegister7PerPort) {
  // Every accepted ADOF (ARCHITECTURE.md), port 2 at a different rate from
  // port 1: exactly ADOF messages per simulated second on each.
  const int adofs[] = {1, 2, 4, 5, 10, 20, 25, 40, 50, 100, 200};
  for (std::size_t i = 0; i < std::size(adofs); ++i) {
    const int a1 = adofs[i], a2 = adofs[(i + 5) % std::size(adofs)];
    Fixture f;
    write(*f.regs, 6, "1", P1);  // YPR
    write(*f.regs, 7, std::to_string(a1), P1);
    write(*f.regs, 6, "14", P2);  // YMR
    write(*f.regs, 7, std::to_string(a2), P2);
    std::size_t n1 = 0, n2 = 0;
    for (std::int64_t t = 0; t < 3 * 800; ++t) {  // drained every tick, as the pty writer does
      f.run(1, t);
      for (const auto& line : lines(f.text(P1))) EXPECT_EQ(line.rfind("$VNYPR,", 0), 0u) << line;
      for (const auto& line : lines(f.text(P2))) EXPECT_EQ(line.rfind("$VNYMR,", 0), 0u) << line;
      n1 += countLines(f.text(P1));
      n2 += countLines(f.text(P2));
      EXPECT_FALSE(f.out->port(P1).overflowed() || f.out->port(P2).overflowed());
      f.out->clear();
    }
    EXPECT_EQ(n1, static_cast<std::size_t>(3 * a1)) << "ADOF " << a1;
    EXPECT_EQ(n2, static_cast<std::size_t>(3 * a2)) << "ADOF " << a2;
  }
}

TEST(OutputGenerator, AsyncAsciiGoesOutAtEvenlySpacedTicks) {
  Fixture f;
  write(*f.regs, 6, "1", P1);
  write(*f.regs, 7, "25", P1);  // every 32 ticks
  std::vector<std::int64_t> at;
  for (std::int64_t t = 0; t < 200; ++t) {
    f.out->clear();
    f.run(1, t);
    if (!f.out->port(P1).empty()) at.push_back(t);
  }
  EXPECT_EQ(at, (std::vector<std::int64_t>{0, 32, 64, 96, 128, 160, 192}));
}

TEST(OutputGenerator, BinaryRateIs800OverRateDivisorOnTheSelectedPorts) {
  bin::OutputSelection sel;
  sel.set(bin::Group::kCommon, bin::common::kTimeStartup);
  for (int divisor : {1, 2, 3, 7, 8, 16, 80, 160, 800}) {
    Fixture f;
    setBinary(*f.regs, 1, 1, static_cast<std::uint16_t>(divisor), sel);      // port 1
    setBinary(*f.regs, 2, 2, static_cast<std::uint16_t>(divisor * 2), sel);  // port 2
    setBinary(*f.regs, 3, 3, 400, sel);                                      // both
    const std::int64_t ticks = 1600;  // two simulated seconds
    f.run(ticks);
    const auto expected = [&](int d) { return static_cast<std::size_t>((ticks + d - 1) / d); };  // ticks 0, d, 2d, ...
    EXPECT_EQ(packets(f.out->port(P1).bytes()).size(), expected(divisor) + expected(400)) << divisor;
    EXPECT_EQ(packets(f.out->port(P2).bytes()).size(), expected(2 * divisor) + expected(400)) << divisor;
  }
}

TEST(OutputGenerator, RateDivisorZeroOrModeZeroSendsNothing) {
  bin::OutputSelection sel;
  sel.set(bin::Group::kCommon, bin::common::kYawPitchRoll);
  Fixture f;
  setBinary(*f.regs, 1, 3, 0, sel);  // poll only
  setBinary(*f.regs, 2, 0, 1, sel);  // not sent automatically
  f.run(800);
  EXPECT_TRUE(f.out->port(P1).empty());
  EXPECT_TRUE(f.out->port(P2).empty());
}

// --- async ASCII contents ---------------------------------------------------

ascii::AsyncMessage asyncAt(Fixture& f, ascii::AsyncType type) {
  write(*f.regs, 6, std::to_string(static_cast<int>(type)), P1);
  write(*f.regs, 7, "200", P1);
  f.out->clear();
  f.run(1, 4000);  // a tick where 200 Hz outputs go out
  auto msg = ascii::parseAsync(f.text(P1));
  EXPECT_TRUE(msg.ok()) << f.text(P1) << ": " << msg.message();
  if (!msg.ok()) return {ascii::makePayload(type), {}, {}};
  EXPECT_EQ(msg->type(), type);
  return *msg;
}

void expectVec(const ascii::Vec3f& got, float x, float y, float z, float tol, const char* what) {
  EXPECT_NEAR(got[0], x, tol) << what;
  EXPECT_NEAR(got[1], y, tol) << what;
  EXPECT_NEAR(got[2], z, tol) << what;
}

// Tolerances are half a unit of the printed last digit (async_ascii.cc formats).
constexpr float kAngleTol = 0.0005f, kAccelTol = 0.0005f, kGyroTol = 0.0000005f, kMagTol = 0.00005f;

TEST(OutputGenerator, EveryAsyncTypeParsesBackToTheSnapshot) {
  using T = ascii::AsyncType;
  Fixture f;
  {
    auto m = std::get<ascii::YawPitchRoll>(asyncAt(f, T::kYpr).payload);
    expectVec(m.ypr, 10.071f, 0.278f, -2.026f, kAngleTol, "YPR");
  }
  {
    auto m = std::get<ascii::Quaternion>(asyncAt(f, T::kQtn).payload);
    EXPECT_NEAR(m.quaternion[0], 0.5f, 1e-6f);
    EXPECT_NEAR(m.quaternion[1], -0.5f, 1e-6f);
    EXPECT_NEAR(m.quaternion[2], 0.5f, 1e-6f);
    EXPECT_NEAR(m.quaternion[3], 0.5f, 1e-6f);  // scalar last
  }
  {
    auto m = std::get<ascii::QuaternionMagAccelRate>(asyncAt(f, T::kQmr).payload);
    EXPECT_NEAR(m.quaternion[3], 0.5f, 1e-6f);
    expectVec(m.mag, 0.25f, -0.125f, 0.4375f, kMagTol, "QMR mag");
    expectVec(m.accel, 0.125f, 0.25f, -9.75f, kAccelTol, "QMR accel");
    expectVec(m.gyro, 0.001f, -0.002f, 0.003f, kGyroTol, "QMR gyro");
  }
  {
    auto m = std::get<ascii::DirectionCosineMatrix>(asyncAt(f, T::kDcm).payload);
    const float row_major[9] = {0.125f, 0.25f, 0.5f, -0.125f, -0.25f, -0.5f, 0.0625f, 0.75f, -1.0f};
    for (int i = 0; i < 9; ++i) EXPECT_NEAR(m.dcm[static_cast<std::size_t>(i)], row_major[i], 1e-6f) << i;
  }
  expectVec(std::get<ascii::Magnetic>(asyncAt(f, T::kMag).payload).mag, 0.25f, -0.125f, 0.4375f, kMagTol, "MAG");
  expectVec(std::get<ascii::Acceleration>(asyncAt(f, T::kAcc).payload).accel, 0.125f, 0.25f, -9.75f, kAccelTol,
            "ACC");
  expectVec(std::get<ascii::AngularRate>(asyncAt(f, T::kGyr).payload).gyro, 0.001f, -0.002f, 0.003f, kGyroTol,
            "GYR");
  {
    auto m = std::get<ascii::MagAccelRate>(asyncAt(f, T::kMar).payload);
    expectVec(m.mag, 0.25f, -0.125f, 0.4375f, kMagTol, "MAR mag");
    expectVec(m.accel, 0.125f, 0.25f, -9.75f, kAccelTol, "MAR accel");
    expectVec(m.gyro, 0.001f, -0.002f, 0.003f, kGyroTol, "MAR gyro");
  }
  {
    auto m = std::get<ascii::YprMagAccelRate>(asyncAt(f, T::kYmr).payload);
    expectVec(m.ypr, 10.071f, 0.278f, -2.026f, kAngleTol, "YMR ypr");
    expectVec(m.mag, 0.25f, -0.125f, 0.4375f, kMagTol, "YMR mag");
    expectVec(m.accel, 0.125f, 0.25f, -9.75f, kAccelTol, "YMR accel");
    expectVec(m.gyro, 0.001f, -0.002f, 0.003f, kGyroTol, "YMR gyro");
  }
  {
    auto m = std::get<ascii::YprBodyAccelRate>(asyncAt(f, T::kYba).payload);
    expectVec(m.ypr, 10.071f, 0.278f, -2.026f, kAngleTol, "YBA ypr");
    expectVec(m.body_accel, 0.5f, -0.25f, 0.125f, kAccelTol, "YBA accel (gravity removed, body)");
    expectVec(m.gyro, 0.001f, -0.002f, 0.003f, kGyroTol, "YBA gyro");
  }
  {
    auto m = std::get<ascii::YprInertialAccelRate>(asyncAt(f, T::kYia).payload);
    expectVec(m.inertial_accel, -0.009f, -0.027f, 0.084f, kAccelTol, "YIA accel (gravity removed, NED)");
  }
  {
    auto m = std::get<ascii::ImuMeasurements>(asyncAt(f, T::kImu).payload);
    expectVec(m.mag, -2.0841f, 0.381f, 1.25f, kMagTol, "IMU mag (uncompensated)");
    expectVec(m.accel, 0.381f, -0.005f, -9.812f, kAccelTol, "IMU accel (uncompensated)");
    expectVec(m.gyro, -0.005683f, 0.00125f, 0.0025f, kGyroTol, "IMU gyro (uncompensated)");
    EXPECT_NEAR(m.temperature, 21.6f, 0.05f);
    EXPECT_NEAR(m.pressure, 99.761f, 0.0005f);
  }
  {
    auto m = std::get<ascii::GnssLla>(asyncAt(f, T::kGps).payload);
    EXPECT_NEAR(m.tow, 333733.5, 1e-6);
    EXPECT_EQ(m.week, 1694);
    EXPECT_EQ(m.fix, 3);
    EXPECT_EQ(m.num_sats, 9);
    EXPECT_NEAR(m.lla[0], 32.95622080, 5e-9);
    EXPECT_NEAR(m.lla[1], -96.71415970, 5e-9);
    EXPECT_NEAR(m.lla[2], 169.457, 5e-4);
    expectVec(m.vel_ned, 3.0f, 4.0f, -0.5f, 0.0005f, "GPS vel");
    expectVec(m.pos_acc, 2.5f, 3.0f, 4.5f, 0.0005f, "GPS pos acc");
    EXPECT_NEAR(m.speed_acc, 0.25f, 0.0005f);
    EXPECT_NEAR(m.time_acc, 2.0e-8f, 5e-11f);
  }
  {
    auto m = std::get<ascii::GnssEcef>(asyncAt(f, T::kGpe).payload);
    EXPECT_NEAR(m.position[0], -626351.600, 5e-4);
    EXPECT_NEAR(m.position[1], -5320494.250, 5e-4);
    EXPECT_NEAR(m.position[2], 3449967.125, 5e-4);
    expectVec(m.velocity, -1.25f, 2.5f, 0.75f, 0.0005f, "GPE vel");
  }
  {
    auto m = std::get<ascii::InsLla>(asyncAt(f, T::kIns).payload);
    EXPECT_NEAR(m.tow, 333733.000159, 1e-6);
    EXPECT_EQ(m.week, 1694);
    EXPECT_EQ(m.status, 0x0006);
    expectVec(m.ypr, 10.071f, 0.278f, -2.026f, kAngleTol, "INS ypr");
    EXPECT_NEAR(m.lla[0], 32.95680804, 5e-9);
    EXPECT_NEAR(m.lla[2], 179.592, 5e-4);
    expectVec(m.vel_ned, 0.181f, -0.073f, -0.05f, 0.0005f, "INS vel");
    EXPECT_NEAR(m.att_uncertainty, 1.5f, 0.05f);  // the largest of YprU
    EXPECT_NEAR(m.pos_uncertainty, 7.8f, 0.05f);
    EXPECT_NEAR(m.vel_uncertainty, 0.23f, 0.005f);
  }
  {
    auto m = std::get<ascii::InsEcef>(asyncAt(f, T::kIne).payload);
    EXPECT_NEAR(m.position[0], -626343.875, 5e-4);
    expectVec(m.velocity, -0.125f, 0.375f, 0.25f, 0.0005f, "INE vel");
  }
  {
    auto m = std::get<ascii::InsStateLla>(asyncAt(f, T::kIsl).payload);
    EXPECT_NEAR(m.lla[1], -96.71414860, 5e-9);
    expectVec(m.accel, 0.125f, 0.25f, -9.75f, kAccelTol, "ISL accel (body, with gravity)");
    expectVec(m.gyro, 0.001f, -0.002f, 0.003f, kGyroTol, "ISL rate");
  }
  {
    auto m = std::get<ascii::InsStateEcef>(asyncAt(f, T::kIse).payload);
    EXPECT_NEAR(m.position[2], 3450022.625, 5e-3);
    expectVec(m.velocity, -0.125f, 0.375f, 0.25f, 0.0005f, "ISE vel");
  }
  {
    auto m = std::get<ascii::Heave>(asyncAt(f, T::kHve).payload);
    EXPECT_NEAR(m.heave, -0.122f, 0.0005f);
    EXPECT_NEAR(m.heave_rate, 0.25f, 0.0005f);
    EXPECT_NEAR(m.delayed_heave, -0.5f, 0.0005f);
  }
  {
    // DTV: the port's own integral since start-up (4001 ticks of this fixture).
    auto m = std::get<ascii::DeltaThetaVelocity>(asyncAt(f, T::kDtv).payload);
    EXPECT_GT(m.delta_time, 0.0f);
  }
}

TEST(OutputGenerator, SerialCountAndStatusFollowRegister30) {
  struct Case {
    const char* reg30;
    std::optional<std::uint32_t> count;
    std::optional<std::uint16_t> status;
  };
  // Snapshot: SyncIn count 17, SyncIn time 250000 us, SyncOut count 42,
  // PPS time 1162704 us, VPE status 0x1234, INS status 0x0006.
  const Case cases[] = {
      {"0,0,0,0,1,0,1", std::nullopt, std::nullopt}, {"1,0,0,0,1,0,1", 17u, std::nullopt},
      {"2,0,0,0,1,0,1", 250000u, std::nullopt},      {"3,0,0,0,1,0,1", 42u, std::nullopt},
      {"4,1,0,0,1,0,1", 1162704u, std::uint16_t{0x1234}}, {"0,2,0,0,1,0,1", std::nullopt, std::uint16_t{0x0006}},
  };
  for (const auto& c : cases) {
    Fixture f;
    write(*f.regs, 30, c.reg30);
    write(*f.regs, 6, "1", P1);
    write(*f.regs, 7, "200", P1);
    f.run(1);
    auto msg = ascii::parseAsync(f.text(P1));
    ASSERT_TRUE(msg.ok()) << f.text(P1) << msg.message();
    EXPECT_EQ(msg->count, c.count) << c.reg30;
    EXPECT_EQ(msg->status, c.status) << c.reg30;
  }
}

TEST(OutputGenerator, SerialCountAppendsLikeTheManualExample) {
  // 5.2.10: "$VNYPR,+010.071,+000.278,-002.026,T1162704*2F" with SerialCount on.
  Fixture f;
  write(*f.regs, 30, "4,0,0,0,1,0,1");
  write(*f.regs, 6, "1", P1);
  write(*f.regs, 7, "200", P1);
  f.run(1);
  EXPECT_EQ(f.text(P1), "$VNYPR,+010.071,+000.278,-002.026,T1162704*2F\r\n");
}

TEST(OutputGenerator, Crc16ModeOfRegister30) {
  Fixture f;
  write(*f.regs, 30, "0,0,0,0,3,0,1");
  write(*f.regs, 6, "1", P1);
  write(*f.regs, 7, "200", P1);
  f.run(1);
  auto line = ascii::parseLine(f.text(P1), ascii::ParseOptions::fromDevice());
  ASSERT_TRUE(line.ok()) << f.text(P1) << line.message();
  EXPECT_EQ(line->checksum, ascii::Checksum::kCrc16);
  const std::string_view text = f.text(P1);
  EXPECT_EQ(text.size() - text.find('*'), 1u + 4u + 2u);  // *hhhh\r\n
}

// --- binary contents, polls -------------------------------------------------

bin::OutputSelection mixedSelection() {
  bin::OutputSelection sel;
  sel.set(bin::Group::kCommon, bin::common::kTimeStartup).set(bin::Group::kCommon, bin::common::kYawPitchRoll);
  sel.set(bin::Group::kTime, bin::time::kGpsTow).set(bin::Group::kTime, bin::time::kGpsWeek);
  sel.set(bin::Group::kImu, bin::imu::kUncompAccel).set(bin::Group::kImu, bin::imu::kTemp);
  sel.set(bin::Group::kGnss, bin::gnss::kFix).set(bin::Group::kGnss, bin::gnss::kPosLla);
  sel.set(bin::Group::kAttitude, bin::attitude::kQuaternion).set(bin::Group::kAttitude, bin::attitude::kHeave);
  sel.set(bin::Group::kIns, bin::ins::kInsStatus).set(bin::Group::kIns, bin::ins::kVelNed);
  return sel;
}

void expectSnapshotValues(const bin::BinaryOutput& d) {
  EXPECT_EQ(d.time.startup_ns, 123456789000ull);
  EXPECT_EQ(d.time.gps_tow_ns, 333733000159000ull);
  EXPECT_EQ(d.time.gps_week, 1694);
  EXPECT_EQ(d.attitude.ypr, Eigen::Vector3f(10.071f, 0.278f, -2.026f));
  EXPECT_EQ(d.imu.uncomp_accel, Eigen::Vector3f(0.381f, -0.005f, -9.812f));
  EXPECT_EQ(d.imu.temperature, 21.6f);
  EXPECT_EQ(d.gnss.fix, bin::GnssFix::k3D);
  EXPECT_EQ(d.gnss.pos_lla, Eigen::Vector3d(32.95622080, -96.71415970, 169.457));
  EXPECT_EQ(d.attitude.quaternion.w(), 0.5f);
  EXPECT_EQ(d.attitude.quaternion.y(), -0.5f);
  EXPECT_EQ(d.attitude.heave.heave, -0.122f);
  EXPECT_EQ(d.ins.status.raw, 0x0006);
  EXPECT_EQ(d.ins.vel_ned, Eigen::Vector3f(0.181f, -0.073f, -0.05f));
}

TEST(OutputGenerator, BinaryPacketsDecodeToTheSnapshot) {
  Fixture f;
  setBinary(*f.regs, 2, 1, 8, mixedSelection());
  f.run(1);
  auto ps = packets(f.out->port(P1).bytes());
  ASSERT_EQ(ps.size(), 1u);
  auto decoded = std::make_unique<bin::BinaryOutput>();
  auto st = bin::decodePacket(ps[0], *decoded);
  ASSERT_TRUE(st.ok()) << st.message();
  EXPECT_EQ(decoded->present, mixedSelection());
  expectSnapshotValues(*decoded);
}

TEST(OutputGenerator, BothPortsGetTheSamePacket) {
  Fixture f;
  setBinary(*f.regs, 3, 3, 4, mixedSelection());
  f.run(1);
  EXPECT_FALSE(f.out->port(P1).empty());
  EXPECT_TRUE(std::ranges::equal(f.out->port(P1).bytes(), f.out->port(P2).bytes()));
}

TEST(OutputGenerator, PollBinaryGivesThePacketAndResetsItsIntegrals) {
  Fixture f;
  bin::OutputSelection sel = mixedSelection();
  sel.set(bin::Group::kCommon, bin::common::kDeltaThetaVel);
  setBinary(*f.regs, 1, 0, 0, sel);  // poll only
  f.snapshot->tick_delta_theta = {0.0, 0.0, 0.001};
  f.run(10);
  EXPECT_TRUE(f.out->port(P1).empty());
  std::vector<std::uint8_t> buf(2048);
  auto d = std::make_unique<bin::BinaryOutput>();
  auto n = f.gen->pollBinary(1, *f.snapshot, *f.regs, buf);
  ASSERT_TRUE(n.ok()) << n.message();
  ASSERT_TRUE(bin::decodePacket(std::span(buf).first(*n), *d).ok());
  expectSnapshotValues(*d);
  EXPECT_FLOAT_EQ(d->imu.delta_time, 10.0f / 800.0f);
  EXPECT_NEAR(d->imu.delta_theta.z(), 10 * 0.001 * 180 / M_PI, 1e-5);
  n = f.gen->pollBinary(1, *f.snapshot, *f.regs, buf);  // right after: an empty interval
  ASSERT_TRUE(n.ok());
  ASSERT_TRUE(bin::decodePacket(std::span(buf).first(*n), *d).ok());
  EXPECT_EQ(d->imu.delta_time, 0.0f);
  EXPECT_EQ(d->imu.delta_theta.z(), 0.0f);
}

TEST(OutputGenerator, PollBinaryErrors) {
  Fixture f;
  std::vector<std::uint8_t> buf(2048);
  auto n = f.gen->pollBinary(4, *f.snapshot, *f.regs, buf);
  ASSERT_FALSE(n.ok());
  EXPECT_NE(n.message().find("1, 2 or 3"), std::string::npos) << n.message();
  n = f.gen->pollBinary(2, *f.snapshot, *f.regs, buf);  // factory default: no fields
  ASSERT_FALSE(n.ok());
  EXPECT_NE(n.message().find("register 76"), std::string::npos) << n.message();
  setBinary(*f.regs, 2, 0, 0, mixedSelection());
  std::vector<std::uint8_t> tiny(8);
  EXPECT_FALSE(f.gen->pollBinary(2, *f.snapshot, *f.regs, tiny).ok());
}

// --- pause ------------------------------------------------------------------

TEST(OutputGenerator, PausedPortGetsNothingAndTheOtherCarriesOn) {
  Fixture f;
  write(*f.regs, 6, "30", P1);  // DTV
  write(*f.regs, 7, "10", P1);
  write(*f.regs, 6, "1", P2);
  write(*f.regs, 7, "10", P2);
  bin::OutputSelection sel;
  sel.set(bin::Group::kCommon, bin::common::kTimeStartup);
  setBinary(*f.regs, 1, 3, 80, sel);  // 10 Hz on both ports
  f.gen->setPaused(P1, true);
  f.run(800);
  EXPECT_TRUE(f.out->port(P1).empty());
  EXPECT_EQ(countLines(f.text(P2)), 10u);
  EXPECT_EQ(f.out->port(P2).size(), 10u * lines(f.text(P2))[0].size() + 10u * bin::packetSize(sel));
  // Resumed: port 1's first DTV covers the paused second too (its integral
  // was never output, so never reset).
  f.gen->setPaused(P1, false);
  f.out->clear();
  f.run(1, 800);
  auto msg = ascii::parseAsync(lines(f.text(P1))[0]);
  ASSERT_TRUE(msg.ok()) << msg.message();
  EXPECT_NEAR(std::get<ascii::DeltaThetaVelocity>(msg->payload).delta_time, 801.0 / 800.0, 5e-7);
}

TEST(OutputGenerator, BufferOverflowDropsWholeMessagesAndSaysSo) {
  Fixture f;
  write(*f.regs, 6, "14", P1);
  write(*f.regs, 7, "200", P1);
  f.run(800 * 20);  // never drained: 4000 lines do not fit 64 KiB
  const auto& port = f.out->port(P1);
  EXPECT_TRUE(port.overflowed());
  for (const auto& line : lines(port.text())) ASSERT_TRUE(ascii::parseAsync(line).ok()) << line;
}

// --- register reads ---------------------------------------------------------

TEST(OutputGenerator, RegisterReadsCarryTheAsyncValues) {
  Fixture f;
  f.run(1);
  for (auto type : ascii::kAllAsyncTypes) {
    const auto id = ascii::measurementRegister(type);
    if (!id || type == ascii::AsyncType::kDtv) continue;
    std::array<char, 512> buf{};
    ascii::LineWriter w(buf);
    w.header("VNRRG");
    w.fieldUnsigned(*id, 2);
    ASSERT_TRUE(f.gen->writeRegisterFields(*id, w)) << int(*id);
    auto read = w.finish(ascii::Checksum::k8Bit);
    ASSERT_TRUE(read.ok()) << read.message();
    // The async output of the same type at the same instant.
    write(*f.regs, 6, std::to_string(static_cast<int>(type)), P1);
    write(*f.regs, 7, "1", P1);
    f.out->clear();
    f.run(1, 0);
    const std::string async(f.text(P1));
    const std::string read_fields(read->substr(read->find(',', 7)));     // after "$VNRRG,<id>"
    const std::string async_fields(async.substr(async.find(',')));
    EXPECT_EQ(read_fields.substr(0, read_fields.find('*')), async_fields.substr(0, async_fields.find('*')))
        << asyncHeader(type);
    write(*f.regs, 6, "0", P1);
  }
  std::array<char, 64> buf{};
  ascii::LineWriter w(buf);
  EXPECT_FALSE(f.gen->writeRegisterFields(5, w));
  EXPECT_FALSE(f.gen->writeRegisterFields(-1, w));
}

TEST(OutputGenerator, Register80ReadsResetTheirOwnIntegral) {
  Fixture f;
  f.snapshot->tick_delta_v = {0.0, 0.0, -9.8 / 800};
  f.run(40);
  std::array<char, 256> buf{};
  ascii::LineWriter w(buf);
  w.header("VNRRG");
  w.field("80");
  ASSERT_TRUE(f.gen->writeRegisterFields(80, w));
  auto line = w.finish(ascii::Checksum::k8Bit);
  ASSERT_TRUE(line.ok());
  auto parsed = ascii::parseLine(*line);
  ASSERT_TRUE(parsed.ok());
  auto payload = ascii::parseAsyncFields(ascii::AsyncType::kDtv, parsed->fields.from(1));
  ASSERT_TRUE(payload.ok()) << payload.message();
  const auto& dtv = std::get<ascii::DeltaThetaVelocity>(*payload);
  EXPECT_NEAR(dtv.delta_time, 0.05f, 5e-7f);
  EXPECT_NEAR(dtv.delta_velocity[2], -0.49f, 5e-4f);
  EXPECT_EQ(f.gen->registerIntegral().count(), 0);
}

}  // namespace
}  // namespace vn::sim
