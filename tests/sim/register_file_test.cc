#include "vn/sim/register_file.h"

#include <unistd.h>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace vn::sim {
namespace {

using protocol::ErrorCode;

std::string tempPath(const char* tag) {
  return (std::filesystem::temp_directory_path() /
          ("vn_regfile_" + std::string(tag) + "_" + std::to_string(::getpid())))
      .string();
}

std::string ascii(const protocol::RegisterValue& v) { return protocol::formatAsciiFields(v); }

TEST(RegisterFile, StartsAtFactoryDefaults) {
  RegisterFile regs;
  EXPECT_EQ(ascii(regs.get(5)), "115200");  // manual 5.4
  EXPECT_EQ(ascii(regs.get(7)), "40");
  EXPECT_EQ(regs.get(6).integer(0), 22);  // INS_LLA
}

TEST(RegisterFile, ErrorsCarryTheDeviceCodes) {
  RegisterFile regs;
  EXPECT_EQ(regs.read(200, SerialPort::kOne).code(), ErrorCode::kInvalidRegister);
  EXPECT_EQ(regs.write(1, "VN-100", SerialPort::kOne).code(), ErrorCode::kUnauthorizedAccess);
  EXPECT_EQ(regs.write(5, "12345", SerialPort::kOne).code(), ErrorCode::kInvalidParameter);
  EXPECT_EQ(regs.write(23, "1,0,0", SerialPort::kOne).code(), ErrorCode::kNotEnoughParameters);
  EXPECT_EQ(regs.write(7, "40,1,1", SerialPort::kOne).code(), ErrorCode::kTooManyParameters);
  EXPECT_EQ(ascii(regs.get(5)), "115200");  // nothing changed by refused writes
}

TEST(RegisterFile, PerPortRegistersFollowTheOptionalPortParameter) {
  RegisterFile regs;
  auto echoed = regs.write(7, "10,2", SerialPort::kOne);
  ASSERT_TRUE(echoed.ok()) << echoed.message();
  EXPECT_EQ(ascii(*echoed), "10,2");  // the response echoes the port it was given
  EXPECT_EQ(ascii(*regs.read(7, SerialPort::kTwo)), "10");
  EXPECT_EQ(ascii(*regs.read(7, SerialPort::kOne)), "40");
  ASSERT_TRUE(regs.write(7, "20", SerialPort::kTwo).ok());  // no parameter: the active port
  EXPECT_EQ(ascii(*regs.read(7, SerialPort::kTwo)), "20");
  EXPECT_EQ(ascii(*regs.read(7, SerialPort::kOne)), "40");
}

TEST(RegisterFile, SyncStatusCountersResetOnlyOnZero) {
  RegisterFile regs;
  auto status = regs.get(33);
  status.setInteger("SyncInCount", 17);
  status.setInteger("SyncOutCount", 5);
  regs.set(status);
  ASSERT_TRUE(regs.write(33, "3,0,0", SerialPort::kOne).ok());
  EXPECT_EQ(regs.get(33).integer("SyncInCount"), 17);  // nonzero: no effect
  EXPECT_EQ(regs.get(33).integer("SyncOutCount"), 0);
}

TEST(RegisterFile, SaveAndLoadRestoreEveryWritableRegister) {
  std::string path = tempPath("nvm");
  RegisterFile regs;
  ASSERT_TRUE(regs.write(0, "TRUCK_7", SerialPort::kOne).ok());
  ASSERT_TRUE(regs.write(5, "921600,2", SerialPort::kOne).ok());
  ASSERT_TRUE(regs.write(23, "1,0,0,0,1.1,0,0,0,0.9,0.01,-0.02,0.3", SerialPort::kOne).ok());
  ASSERT_TRUE(regs.save(path).ok());

  RegisterFile fresh;
  auto loaded = fresh.load(path);
  ASSERT_TRUE(loaded.ok()) << loaded.message();
  EXPECT_TRUE(*loaded);
  for (const auto& spec : protocol::allRegisters()) {
    if (!spec.writable()) continue;
    EXPECT_EQ(fresh.get(spec.id), regs.get(spec.id)) << spec.name;
    if (RegisterFile::perPort(spec.id)) {
      EXPECT_EQ(fresh.get(spec.id, SerialPort::kTwo), regs.get(spec.id, SerialPort::kTwo));
    }
  }
  EXPECT_EQ(ascii(fresh.get(5, SerialPort::kTwo)), "921600");
  std::filesystem::remove(path);
}

TEST(RegisterFile, MissingFileMeansNothingStored) {
  RegisterFile regs;
  auto loaded = regs.load(tempPath("absent"));
  ASSERT_TRUE(loaded.ok());
  EXPECT_FALSE(*loaded);
}

TEST(RegisterFile, CorruptFileIsRefusedWholeWithTheLineNamed) {
  std::string path = tempPath("corrupt");
  {
    std::ofstream out(path);
    out << "0,GOOD_TAG\n5,12345\n";
  }
  RegisterFile regs;
  auto loaded = regs.load(path);
  ASSERT_FALSE(loaded.ok());
  EXPECT_NE(loaded.message().find(":2:"), std::string::npos) << loaded.message();
  EXPECT_EQ(regs.get(0).text(), "");  // the good first line was not applied either
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace vn::sim
