// vnctl as a process against vn-sim, through vn-driver over LCM and straight
// to the pty: info, read, write with read-back, the driver's refusal without
// --allow-writes, a device error, no driver, dump/load --dry-run, apply-cal,
// monitor --once.  Each test has its own pty and LCM URL (offsets 40-59).
#include <gtest/gtest.h>
#include <lcm/lcm-cpp.hpp>

#include <fstream>

#include "../driver/sim_process.h"
#include "run_program.h"
#include "vn/calib/calibration_result.h"
#include "vn/status_t.hpp"

namespace vn::ctl {
namespace {

using namespace std::chrono_literals;
using driver::testing::Process;
using testing::ProgramRun;

const std::string kSim = VN_BINARY_DIR "/tools/vn-sim";
const std::string kDriver = VN_BINARY_DIR "/driver/vn-driver";
const std::string kVnctl = VN_BINARY_DIR "/tools/vnctl";

// vn-sim, and vn-driver on its pty unless `driver` is false.
struct Rig {
  Rig(const std::string& tag, int offset, bool with_driver, std::vector<std::string> driver_flags = {})
      : port(driver::testing::uniquePath("ctl_" + tag)), url(driver::testing::uniqueLcm(offset)) {
    sim = std::make_unique<Process>(kSim, driver::testing::simArgs(port, offset));
    ready = driver::testing::waitForPath(port, 10s);
    if (!with_driver) return;
    std::vector<std::string> args = {"--port", port, "--lcm-url", url};
    args.insert(args.end(), driver_flags.begin(), driver_flags.end());
    drv = std::make_unique<Process>(kDriver, args, true);
    ready = ready && awaitStreaming(20s);
  }
  ~Rig() {
    drv.reset();
    sim.reset();
  }
  bool awaitStreaming(std::chrono::milliseconds timeout) {
    lcm::LCM lcm(url);
    bool streaming = false;
    lcm.subscribeFunction(
        "VN200_STATUS",
        +[](const lcm::ReceiveBuffer*, const std::string&, const status_t* s, bool* flag) {
          if (s->link_state == status_t::LINK_STREAMING) *flag = true;
        },
        &streaming);
    auto deadline = std::chrono::steady_clock::now() + timeout;
    while (!streaming && std::chrono::steady_clock::now() < deadline) lcm.handleTimeout(100);
    return streaming;
  }
  ProgramRun vnctl(std::vector<std::string> args) {
    std::vector<std::string> all = {"--lcm-url", url};
    all.insert(all.end(), args.begin(), args.end());
    return testing::runProgram(kVnctl, all);
  }
  ProgramRun direct(std::vector<std::string> args) {
    std::vector<std::string> all = {"--port", port};
    all.insert(all.end(), args.begin(), args.end());
    return testing::runProgram(kVnctl, all);
  }
  std::string port, url;
  std::unique_ptr<Process> sim, drv;
  bool ready = false;
};

const std::vector<std::string> kMag = {"1.5", "0", "0", "0", "1", "0", "0", "0", "1", "0.125", "0", "0"};

std::vector<std::string> with(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

TEST(VnctlProcess, ThroughTheDriverReadsInfoMonitorAndIsRefusedWrites) {
  Rig rig("ro", 40, true);
  ASSERT_TRUE(rig.ready) << "vn-sim + vn-driver did not reach STREAMING";

  ProgramRun info = rig.vnctl({"info"});
  ASSERT_EQ(info.exit, 0) << info.err;
  EXPECT_NE(info.out.find("VN-200"), std::string::npos) << info.out;
  EXPECT_NE(info.out.find("Firmware:"), std::string::npos);
  EXPECT_NE(info.out.find("Baud (5):               921600"), std::string::npos) << info.out;
  // The driver's default outputs: IMU at 800/2 = 400 Hz, GNSS at 5 Hz, INS at 50 Hz.
  EXPECT_NE(info.out.find("serial port 1 at 400 Hz (800/2)"), std::string::npos) << info.out;
  EXPECT_NE(info.out.find("serial port 1 at 5 Hz (800/160)"), std::string::npos) << info.out;
  EXPECT_NE(info.out.find("ASCII async output off"), std::string::npos) << info.out;

  for (const char* name : {"23", "magnetometercompensation"}) {
    ProgramRun read = rig.vnctl({"read", name});
    ASSERT_EQ(read.exit, 0) << read.err;
    EXPECT_NE(read.out.find("23 MagnetometerCompensation"), std::string::npos) << read.out;
    EXPECT_NE(read.out.find("b2"), std::string::npos);
    EXPECT_NE(read.out.find("Gauss"), std::string::npos);
  }

  // No --allow-writes: the driver refuses; vnctl says why and exits 1.
  ProgramRun refused = rig.vnctl(with({"write", "MagnetometerCompensation"}, kMag));
  EXPECT_EQ(refused.exit, 1);
  EXPECT_NE(refused.err.find("--allow-writes"), std::string::npos) << refused.err;
  ProgramRun still = rig.vnctl({"read", "23"});
  ASSERT_EQ(still.exit, 0);
  EXPECT_EQ(still.out.find("1.5"), std::string::npos) << still.out;

  // Bad input: one line on stderr, exit 1.
  ProgramRun unknown = rig.vnctl({"read", "MagnetometerCompensaton"});
  EXPECT_EQ(unknown.exit, 1);
  EXPECT_NE(unknown.err.find("did you mean MagnetometerCompensation"), std::string::npos) << unknown.err;
  EXPECT_EQ(std::count(unknown.err.begin(), unknown.err.end(), '\n'), 1) << unknown.err;
  ProgramRun count = rig.vnctl({"write", "23", "1", "0"});
  EXPECT_EQ(count.exit, 1);
  EXPECT_NE(count.err.find("takes 12 parameters"), std::string::npos) << count.err;
  ProgramRun factory = rig.vnctl({"factory-reset"});
  EXPECT_EQ(factory.exit, 1) << "stdin is not a terminal and no --yes";
  EXPECT_NE(factory.err.find("--yes"), std::string::npos) << factory.err;

  ProgramRun monitor = rig.vnctl({"monitor", "--once"});
  ASSERT_EQ(monitor.exit, 0) << monitor.err;
  EXPECT_NE(monitor.out.find("STREAMING"), std::string::npos) << monitor.out;
  EXPECT_NE(monitor.out.find("VN200_IMU"), std::string::npos) << monitor.out;
  EXPECT_NE(monitor.out.find("accel ["), std::string::npos) << monitor.out;
  // A clean stream: every intact packet published.
  EXPECT_NE(monitor.out.find("not published: unexpected 0  implausible 0  unframed 0  undecodable 0"),
            std::string::npos)
      << monitor.out;
  EXPECT_NE(monitor.out.find("VN200_GNSS"), std::string::npos);
  EXPECT_EQ(monitor.out.find("\x1b["), std::string::npos) << "--once prints plain text";
}

TEST(VnctlProcess, WithAllowWritesWritesReadsBackShowsDeviceErrorsLoadsAndAppliesCalibration) {
  Rig rig("rw", 41, true, {"--allow-writes"});
  ASSERT_TRUE(rig.ready) << "vn-sim + vn-driver did not reach STREAMING";

  ProgramRun write = rig.vnctl(with({"write", "MagnetometerCompensation"}, kMag));
  ASSERT_EQ(write.exit, 0) << write.err;
  EXPECT_NE(write.out.find("written and read back"), std::string::npos);
  ProgramRun read = rig.vnctl({"read", "23"});
  ASSERT_EQ(read.exit, 0);
  EXPECT_NE(read.out.find("1.5"), std::string::npos) << read.out;
  EXPECT_NE(read.out.find("0.125"), std::string::npos) << read.out;

  // Every Common field at 800 Hz on top of the driver's outputs is more than 921600
  // baud carries: the device answers Insufficient Baud Rate (manual 3.7: 0x0C).
  ProgramRun error = rig.vnctl({"write", "BinaryOutput2", "1", "1", "01", "0FFF"});
  EXPECT_EQ(error.exit, 3) << error.out << error.err;
  EXPECT_NE(error.err.find("0x0C Insufficient Baud Rate"), std::string::npos) << error.err;

  // dump, change one register, load --dry-run shows just that.
  ProgramRun dump = rig.vnctl({"dump"});
  ASSERT_EQ(dump.exit, 0) << dump.err;
  std::string yaml = dump.out;
  auto at = yaml.find("  AsyncDataOutputFrequency:");
  ASSERT_NE(at, std::string::npos) << yaml;
  auto adof = yaml.find("Adof: ", at);
  auto eol = yaml.find('\n', adof);
  const std::string old_rate = yaml.substr(adof + 6, eol - adof - 6);
  const std::string new_rate = old_rate == "10" ? "20" : "10";
  yaml.replace(adof, eol - adof, "Adof: " + new_rate);
  const std::string path = driver::testing::uniquePath("ctl_load") + ".yaml";
  std::ofstream(path) << yaml;
  ProgramRun plan = rig.vnctl({"load", path, "--dry-run"});
  ASSERT_EQ(plan.exit, 0) << plan.err;
  EXPECT_NE(plan.out.find("would write 7 AsyncDataOutputFrequency (Async Data Output Frequency): Adof " + old_rate +
                          " -> " + new_rate),
            std::string::npos)
      << plan.out;
  EXPECT_NE(plan.out.find("1 register differ"), std::string::npos) << plan.out;
  ProgramRun unchanged = rig.vnctl({"read", "7"});
  EXPECT_NE(unchanged.out.find(old_rate), std::string::npos) << unchanged.out;
  ProgramRun loaded = rig.vnctl({"load", path});
  ASSERT_EQ(loaded.exit, 0) << loaded.err;
  ProgramRun now = rig.vnctl({"read", "AsyncDataOutputFrequency"});
  EXPECT_NE(now.out.find("Adof                   " + new_rate), std::string::npos) << now.out;
  std::filesystem::remove(path);

  // apply-cal from a vn-calib result file.
  calib::CalibrationFile file;
  calib::CompensationResult mag;
  mag.kind = calib::SensorKind::kMag;
  mag.C << 1.25, 0, 0, 0, 1, 0, 0, 0, 0.75;
  mag.B << 0.03125, 0, -0.0625;
  mag.verdict = calib::Verdict::kAccept;
  mag.recorded_with = calib::RecordingRegisters{};  // recorded at the factory compensation
  file.mag = mag;
  const std::string cal = driver::testing::uniquePath("ctl_cal") + ".yaml";
  ASSERT_TRUE(calib::writeCalibrationFile(cal, file).ok());
  ProgramRun applied = rig.vnctl({"apply-cal", cal});
  ASSERT_EQ(applied.exit, 0) << applied.err;
  EXPECT_NE(applied.out.find("23 MagnetometerCompensation (Magnetometer Compensation) written and read back"),
            std::string::npos)
      << applied.out;
  ProgramRun cal_read = rig.vnctl({"read", "23"});
  EXPECT_NE(cal_read.out.find("1.25"), std::string::npos) << cal_read.out;
  EXPECT_NE(cal_read.out.find("-0.0625"), std::string::npos) << cal_read.out;
  std::filesystem::remove(cal);

  ProgramRun kmd = rig.vnctl({"kmd", "1"});
  EXPECT_EQ(kmd.exit, 0) << kmd.err;
  ProgramRun kad = rig.vnctl({"kad", "0"});
  EXPECT_EQ(kad.exit, 0) << kad.err;
}

TEST(VnctlProcess, NoDriverIsExit2WithTheHint) {
  const std::string url = driver::testing::uniqueLcm(42);
  ProgramRun read = testing::runProgram(kVnctl, {"--lcm-url", url, "read", "23"});
  EXPECT_EQ(read.exit, 2);
  EXPECT_NE(read.err.find("no driver answered on VN200_REG_REQ within 2 s: is vn-driver running with this "
                          "--prefix/--lcm-url?"),
            std::string::npos)
      << read.err;
  ProgramRun other = testing::runProgram(kVnctl, {"--lcm-url", url, "--prefix", "BOAT", "info"});
  EXPECT_EQ(other.exit, 2);
  EXPECT_NE(other.err.find("BOAT_REG_REQ"), std::string::npos) << other.err;
  ProgramRun monitor = testing::runProgram(kVnctl, {"--lcm-url", url, "monitor", "--once"});
  EXPECT_EQ(monitor.exit, 2);
  EXPECT_NE(monitor.err.find("no VN200_STATUS"), std::string::npos) << monitor.err;
}

// A folder or a regular file as --port: one line saying it is not a serial
// port, exit 1 (bad usage) - was "cannot make it exclusive (TIOCEXCL):
// Inappropriate ioctl for device" for a file, exit 2 as if a device were lost.
TEST(VnctlProcess, APortThatIsNotASerialPortIsBadUsage) {
  const std::string dir = driver::testing::uniquePath("vnctl_notaport");
  std::filesystem::create_directories(dir);
  std::ofstream(dir + "/capture.bin") << "x";
  ProgramRun folder = testing::runProgram(kVnctl, {"--port", dir, "info"});
  EXPECT_EQ(folder.exit, 1) << folder.err;
  EXPECT_NE(folder.err.find("--port " + dir + " is a folder, not a serial port"), std::string::npos) << folder.err;
  ProgramRun file = testing::runProgram(kVnctl, {"--port", dir + "/capture.bin", "read", "23"});
  EXPECT_EQ(file.exit, 1) << file.err;
  EXPECT_NE(file.err.find("is not a character device, not a serial port"), std::string::npos) << file.err;
  std::filesystem::remove_all(dir);
}

TEST(VnctlProcess, DirectToThePortWithoutADriver) {
  Rig rig("direct", 43, false);
  ASSERT_TRUE(rig.ready);
  ProgramRun info = rig.direct({"info"});
  ASSERT_EQ(info.exit, 0) << info.err;
  EXPECT_NE(info.out.find("VN-200"), std::string::npos) << info.out;
  // vn-sim starts at the factory baud (manual 5.2.6 default 115200).
  EXPECT_NE(info.out.find("Baud (5):               115200"), std::string::npos) << info.out;
  ProgramRun write = rig.direct(with({"write", "23"}, kMag));
  ASSERT_EQ(write.exit, 0) << write.err;
  ProgramRun read = rig.direct({"read", "MagnetometerCompensation"});
  ASSERT_EQ(read.exit, 0) << read.err;
  EXPECT_NE(read.out.find("1.5"), std::string::npos) << read.out;
  // Negative values are values, not options.
  ProgramRun negative = rig.direct({"write", "GyroCompensation", "1", "0", "0", "0", "1", "0", "0", "0", "1", "-0.5", "0", "-1e-3"});
  ASSERT_EQ(negative.exit, 0) << negative.err;
  ProgramRun gyro = rig.direct({"read", "84"});
  EXPECT_NE(gyro.out.find("-0.5 "), std::string::npos) << gyro.out;
  EXPECT_NE(gyro.out.find("-0.001 "), std::string::npos) << gyro.out;
  ProgramRun readonly = rig.direct({"write", "1", "VN-100"});
  EXPECT_EQ(readonly.exit, 1);
  EXPECT_NE(readonly.err.find("read-only"), std::string::npos) << readonly.err;

  ProgramRun missing = testing::runProgram(kVnctl, {"--port", rig.port + "_missing", "info"});
  EXPECT_EQ(missing.exit, 2);
  EXPECT_NE(missing.err.find(rig.port + "_missing"), std::string::npos) << missing.err;
}

}  // namespace
}  // namespace vn::ctl

namespace vn::ctl {
namespace {

TEST(VnctlProcess, SaveResetAndFactoryResetThroughTheDriver) {
  Rig rig("cmds", 44, true, {"--allow-writes"});
  ASSERT_TRUE(rig.ready) << "vn-sim + vn-driver did not reach STREAMING";
  ASSERT_EQ(rig.vnctl(with({"write", "23"}, kMag)).exit, 0);
  ProgramRun save = rig.vnctl({"save"});
  EXPECT_EQ(save.exit, 0) << save.err;
  EXPECT_NE(save.out.find("saved"), std::string::npos) << save.out;
  ProgramRun sgb = rig.vnctl({"set-gyro-bias"});
  EXPECT_EQ(sgb.exit, 0) << sgb.err;
  ProgramRun sfb = rig.vnctl({"set-filter-bias"});
  EXPECT_EQ(sfb.exit, 0) << sfb.err;

  ProgramRun factory = rig.vnctl({"factory-reset", "--yes"});
  ASSERT_EQ(factory.exit, 0) << factory.err;
  // The driver sees the reset and configures the device again; register 23 is
  // back at its factory identity (manual 6.2.1: 1,0,0,0,1,0,0,0,1,0,0,0).
  ProgramRun read;
  auto deadline = std::chrono::steady_clock::now() + 20s;
  do {
    std::this_thread::sleep_for(500ms);
    read = rig.vnctl({"read", "23"});
  } while ((read.exit != 0 || read.out.find("1.5") != std::string::npos) && std::chrono::steady_clock::now() < deadline);
  ASSERT_EQ(read.exit, 0) << read.err;
  EXPECT_EQ(read.out.find("1.5"), std::string::npos) << read.out;
  EXPECT_NE(read.out.find("c00                    1 "), std::string::npos) << read.out;
  ProgramRun reset = rig.vnctl({"reset"});
  EXPECT_EQ(reset.exit, 0) << reset.err;
}

TEST(VnctlProcess, HelpListsEveryCommandAndTheExitCodes) {
  ProgramRun help = testing::runProgram(kVnctl, {"--help"});
  ASSERT_EQ(help.exit, 0);
  for (const char* command : {"info", "read", "write", "dump", "load", "save", "reset", "factory-reset", "kmd", "kad",
                              "set-gyro-bias", "set-filter-bias", "apply-cal", "monitor", "decode", "list"})
    EXPECT_NE(help.out.find(std::string("  ") + command + " "), std::string::npos) << command;
  for (const char* code : {"0 ok", "1 bad usage", "2 no driver", "3 the device answered with an error", "4 a write reads back"})
    EXPECT_NE(help.out.find(code), std::string::npos) << code;
  ProgramRun none = testing::runProgram(kVnctl, {});
  EXPECT_EQ(none.exit, 1);
  ProgramRun bogus = testing::runProgram(kVnctl, {"frobnicate"});
  EXPECT_EQ(bogus.exit, 1);
}

}  // namespace
}  // namespace vn::ctl
