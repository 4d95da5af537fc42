// NMEA registers 101/102 through the OutputGenerator: rates, GNSS gating,
// ports, and every sentence parsed back with the protocol parser.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "sim_test_snapshot.h"
#include "vn/protocol/nmea.h"
#include "vn/protocol/tss1.h"
#include "vn/sim/nmea_payload.h"
#include "vn/sim/output_generator.h"

namespace vn::sim {
namespace {

namespace nmea = protocol::nmea;
using testing::makeSnapshot;

void write(RegisterFile& regs, int id, const std::string& params, SerialPort port = SerialPort::kOne) {
  auto r = regs.write(id, params, port);
  ASSERT_TRUE(r.ok()) << id << "," << params << ": " << r.message();
}

std::vector<std::string> lines(std::string_view text) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (start < text.size()) {
    std::size_t end = text.find("\r\n", start);
    if (end == std::string_view::npos) end = text.size() - 2;
    out.emplace_back(text.substr(start, end + 2 - start));
    start = end + 2;
  }
  return out;
}

struct Fixture {
  std::unique_ptr<DeviceSnapshot> snapshot = makeSnapshot();
  std::unique_ptr<RegisterFile> regs = std::make_unique<RegisterFile>();
  std::unique_ptr<PortOutputs> out = std::make_unique<PortOutputs>();
  std::unique_ptr<OutputGenerator> gen = std::make_unique<OutputGenerator>();
  Fixture() {
    write(*regs, 6, "0", SerialPort::kOne);
    write(*regs, 6, "0", SerialPort::kTwo);
  }
  void tick(std::int64_t t) {
    snapshot->tick = t;
    gen->tick(*snapshot, *regs, *out);
  }
};

TEST(NmeaOutput, SentencesParseBackToTheSnapshot) {
  Fixture f;
  write(*f.regs, 101, "1,5,0,0,1FFFF");  // every message, port 1, 5 Hz
  f.snapshot->gnss_updated = true;
  f.tick(0);
  const auto ls = lines(f.out->port(SerialPort::kOne).text());
  ASSERT_EQ(ls.size(), 17u) << f.out->port(SerialPort::kOne).text();  // one line each (3 satellites)
  EXPECT_TRUE(f.out->port(SerialPort::kTwo).empty());

  // Bit order: RMC gnss, RMC ins, GGA gnss, GGA ins, GLL gnss, GLL ins, GSA,
  // GSV, HDG, HDT, THS, VTG gnss, VTG ins, ZDA gnss, ZDA ins, PASHR, TSS1.
  constexpr double kLatTol = 1e-6 / 60;  // ddmm.mmmmmm
  {
    auto r = nmea::parseRmc(ls[0]);
    ASSERT_TRUE(r.ok()) << ls[0] << r.message();
    EXPECT_EQ(r->talker, nmea::Talker::kGps);
    EXPECT_TRUE(r->valid);
    EXPECT_NEAR(*r->latitude_deg, 32.95622080, kLatTol);
    EXPECT_NEAR(*r->longitude_deg, -96.71415970, kLatTol);
    EXPECT_NEAR(*r->speed_knots, 5.0 * 3600 / 1852, 0.0005);  // |(3, 4)| m/s
    EXPECT_NEAR(*r->course_true_deg, std::atan2(4.0, 3.0) * 180 / M_PI, 0.005);
    EXPECT_EQ(r->date, (nmea::Date{2016, 1, 26}));
    EXPECT_EQ(r->time->hour, 19);
    EXPECT_NEAR(r->time->second, 44.5, 1e-9);  // GNSS UTC
    EXPECT_NEAR(*r->magnetic_variation_deg, 0.0, 0.005);  // mag_ned has no east component
  }
  {
    auto r = nmea::parseRmc(ls[1]);
    ASSERT_TRUE(r.ok()) << ls[1];
    EXPECT_NEAR(*r->latitude_deg, 32.95680804, kLatTol);
    EXPECT_NEAR(r->time->second, 44.0, 1e-9);  // the INS time (Time group UTC)
  }
  {
    auto g = nmea::parseGga(ls[2]);
    ASSERT_TRUE(g.ok()) << ls[2];
    EXPECT_EQ(g->quality, nmea::GgaQuality::kGps);
    EXPECT_EQ(g->satellites_used, 9);
    EXPECT_NEAR(*g->hdop, 0.83, 0.005);
    EXPECT_NEAR(*g->altitude_msl_m + *g->geoid_separation_m, 169.457, 0.0005);
    auto gi = nmea::parseGga(ls[3]);
    ASSERT_TRUE(gi.ok()) << ls[3];
    EXPECT_EQ(gi->quality, nmea::GgaQuality::kEstimated);
    EXPECT_NEAR(*gi->altitude_msl_m, 179.592, 0.0005);
  }
  {
    auto g = nmea::parseGll(ls[4]);
    ASSERT_TRUE(g.ok()) << ls[4];
    EXPECT_EQ(g->status, nmea::GllStatus::kValid);
    EXPECT_NEAR(*g->latitude_deg, 32.95622080, kLatTol);
    ASSERT_TRUE(nmea::parseGll(ls[5]).ok()) << ls[5];
  }
  {
    auto g = nmea::parseGsa(ls[6]);
    ASSERT_TRUE(g.ok()) << ls[6];
    EXPECT_EQ(g->fix, nmea::FixType::k3d);
    ASSERT_EQ(g->satellites().size(), 2u);  // used for navigation: SV 1 and 10
    EXPECT_EQ(g->satellites()[0], 1);
    EXPECT_EQ(g->satellites()[1], 10);
    EXPECT_NEAR(*g->pdop, 1.34, 0.005);
    EXPECT_NEAR(*g->vdop, 1.05, 0.005);
  }
  {
    auto g = nmea::parseGsv(ls[7]);
    ASSERT_TRUE(g.ok()) << ls[7];
    EXPECT_EQ(g->satellites_in_view, 3);
    EXPECT_EQ(g->satellites[0].id, 1);
    EXPECT_EQ(g->satellites[0].elevation_deg, 26);
    EXPECT_EQ(g->satellites[0].azimuth_deg, 305);
    EXPECT_EQ(g->satellites[0].snr_dbhz, 45);
    EXPECT_EQ(g->satellites[2].snr_dbhz, std::nullopt);  // C/N0 0: not tracked
  }
  {
    auto h = nmea::parseHdg(ls[8]);
    ASSERT_TRUE(h.ok()) << ls[8];
    EXPECT_NEAR(*h->heading_deg, 10.07, 0.005);  // declination 0
    auto t = nmea::parseHdt(ls[9]);
    ASSERT_TRUE(t.ok()) << ls[9];
    EXPECT_NEAR(*t->heading_deg, 10.07, 0.005);
    auto s = nmea::parseThs(ls[10]);
    ASSERT_TRUE(s.ok()) << ls[10];
    EXPECT_EQ(s->mode, nmea::ThsMode::kAutonomous);  // INS tracking
  }
  {
    auto v = nmea::parseVtg(ls[11]);
    ASSERT_TRUE(v.ok()) << ls[11];
    EXPECT_NEAR(*v->speed_kmh, 18.0, 0.0005);
    auto vi = nmea::parseVtg(ls[12]);
    ASSERT_TRUE(vi.ok()) << ls[12];
    EXPECT_NEAR(*vi->speed_kmh, std::hypot(0.181, -0.073) * 3.6, 0.0006);
  }
  {
    auto z = nmea::parseZda(ls[13]);
    ASSERT_TRUE(z.ok()) << ls[13];
    EXPECT_EQ(z->date, (nmea::Date{2016, 1, 26}));
    EXPECT_EQ(z->zone_hours, 0);
    ASSERT_TRUE(nmea::parseZda(ls[14]).ok()) << ls[14];
  }
}

TEST(NmeaOutput, GgaSplitsTheEllipsoidHeightAtTheGeoid) {
  auto snapshot = testing::makeSnapshot();
  snapshot->geoid_undulation = -25.278;  // the manual's GGA example separation
  for (auto source : {nmea::DataSource::kGnss, nmea::DataSource::kIns}) {
    const double h = source == nmea::DataSource::kGnss ? snapshot->out.gnss.pos_lla.z() : snapshot->out.ins.pos_lla.z();
    nmea::Gga g = ggaSentence(*snapshot, source);
    EXPECT_DOUBLE_EQ(*g.geoid_separation_m, -25.278);
    EXPECT_NEAR(*g.altitude_msl_m, h + 25.278, 1e-9);
  }
}

TEST(NmeaOutput, PashrAndTss1CarryAttitudeAndHeaveUp) {
  Fixture f;
  write(*f.regs, 101, "2,10,0,0,18000");  // PASHR (bit 15) and TSS1 (bit 16), port 2
  f.tick(0);
  const auto ls = lines(f.out->port(SerialPort::kTwo).text());
  ASSERT_EQ(ls.size(), 2u);
  auto p = nmea::parsePashr(ls[0]);
  ASSERT_TRUE(p.ok()) << ls[0] << p.message();
  EXPECT_NEAR(*p->heading_deg, 10.07, 0.005);
  EXPECT_NEAR(*p->roll_deg, -2.03, 0.005);
  EXPECT_NEAR(*p->pitch_deg, 0.28, 0.005);
  EXPECT_NEAR(*p->heave_m, 0.12, 0.005);  // device heave -0.122 (down-positive) is 0.122 up
  EXPECT_NEAR(*p->heading_accuracy_deg, 1.5, 0.0005);
  EXPECT_EQ(p->gnss_quality, 1);
  EXPECT_EQ(ls[1].size(), protocol::tss1::kSentenceLength);
  auto t = protocol::tss1::parseTss1(ls[1]);
  ASSERT_TRUE(t.ok()) << ls[1] << t.message();
  EXPECT_NEAR(t->heave_m, 0.12, 0.005);
  EXPECT_NEAR(t->roll_deg, -2.03, 0.005);
  EXPECT_NEAR(t->pitch_deg, 0.28, 0.005);
  EXPECT_NEAR(t->vertical_accel_mps2, -0.084, 0.000625);  // linear accel down 0.084
  EXPECT_NEAR(t->horizontal_accel_mps2, std::hypot(0.009, 0.027), 0.03835);
  EXPECT_EQ(t->status, protocol::tss1::StatusFlag::kFullAidedStable);
}

TEST(NmeaOutput, RatesPerRegisterAndPort) {
  Fixture f;
  write(*f.regs, 101, "1,5,0,0,5");    // RMC gnss + GGA gnss, port 1, 5 Hz
  write(*f.regs, 102, "3,20,0,0,200");  // HDT, both ports, 20 Hz
  f.snapshot->gnss_updated = true;
  std::size_t rmc = 0, hdt1 = 0, hdt2 = 0;
  for (std::int64_t t = 0; t < 1600; ++t) {
    f.out->clear();
    f.tick(t);
    for (const auto& l : lines(f.out->port(SerialPort::kOne).text())) {
      rmc += l.rfind("$GPRMC", 0) == 0;
      hdt1 += l.rfind("$GPHDT", 0) == 0;
    }
    for (const auto& l : lines(f.out->port(SerialPort::kTwo).text())) hdt2 += l.rfind("$GPHDT", 0) == 0;
  }
  EXPECT_EQ(rmc, 10u);  // 5 Hz x 2 s
  EXPECT_EQ(hdt1, 40u);
  EXPECT_EQ(hdt2, 40u);
}

TEST(NmeaOutput, GnssSentencesWaitForTheFirstSolution) {
  Fixture f;
  write(*f.regs, 101, "1,1,0,0,201");  // RMC gnss (0) and HDT ins (9), 1 Hz
  f.snapshot->gnss_updated = false;
  f.tick(0);
  auto ls = lines(f.out->port(SerialPort::kOne).text());
  ASSERT_EQ(ls.size(), 1u);
  EXPECT_EQ(ls[0].rfind("$GPHDT", 0), 0u);
  f.snapshot->gnss_updated = true;  // a solution arrives between outputs
  f.tick(400);
  f.snapshot->gnss_updated = false;
  f.out->clear();
  f.tick(800);
  ls = lines(f.out->port(SerialPort::kOne).text());
  ASSERT_EQ(ls.size(), 2u);
  EXPECT_EQ(ls[0].rfind("$GPRMC", 0), 0u);
}

TEST(NmeaOutput, PausedPortGetsNoSentences) {
  Fixture f;
  write(*f.regs, 101, "3,1,0,0,200");
  f.gen->setPaused(SerialPort::kTwo, true);
  f.tick(0);
  EXPECT_EQ(lines(f.out->port(SerialPort::kOne).text()).size(), 1u);
  EXPECT_TRUE(f.out->port(SerialPort::kTwo).empty());
}

}  // namespace
}  // namespace vn::sim
