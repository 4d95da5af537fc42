// vnctl's commands, one function each.  They validate everything before
// sending anything, return what to print and the exit code, and never print.
#pragma once
#include <span>
#include <string>
#include <string_view>

#include "vn/ctl/client.h"
#include "vn/ctl/outcome.h"

namespace vn::ctl {

// Every register the catalogue has: ID, short name, access, field names.
Outcome listRegisters();
// Model, serial, firmware, hardware revision, baud and the outputs now
// configured (registers 6, 7 and 75-77 decoded).
Outcome info(Client& client);
// `reg` by number or name.
Outcome readRegister(Client& client, std::string_view reg);
// Validated, written, read back and compared.
Outcome writeRegister(Client& client, std::string_view reg, std::span<const std::string> values);
// Every readable register as YAML (config_file.h).  A register that cannot
// be read is a comment in the text and makes the outcome a failure.
Outcome dump(Client& client);

struct LoadOptions {
  // Print the plan (the registers that differ, field by field) and send no write.  Default false.
  bool dry_run = false;
};
// Writes back the registers of a dumped file whose device print differs
// from the device's; every write is read back.  The whole file is validated
// first, so a bad file sends nothing.
Outcome load(Client& client, const std::string& path, const LoadOptions& options = {});

Outcome save(Client& client);          // $VNWNV
Outcome reset(Client& client);         // $VNRST
Outcome factoryReset(Client& client);  // $VNRFS (the program asks for confirmation)
// kmd / kad: `present` must be "0" (disturbance gone) or "1" (present).
Outcome knownMagneticDisturbance(Client& client, std::string_view present);
Outcome knownAccelerationDisturbance(Client& client, std::string_view present);
Outcome setGyroBias(Client& client);   // $VNSGB
Outcome setFilterBias(Client& client); // $VNSFB

struct ApplyCalOptions {
  // Write Settings after every register was written and verified, so the
  // compensation survives a reset.  Default false.
  bool save = false;
  // Apply results whose verdict is marginal or reject.  Default false.
  bool force = false;
  // For a result without recorded_with: compose with the registers the
  // device holds now (registers 23/26 for mag, 26 for accel/gyro), as
  // `vn-calib --apply` does right after a recording.  Default false: such a
  // result is refused, since its register value depends on them.
  bool recorded_with_current = false;
};
// Registers 23 (mag), 25 (accel) and 84 (gyro) from a calibration result
// file (calib/vn/calib/calibration_result.h), each written and read back.
// The values written are the file's fits composed with the registers they
// were recorded with (calib/vn/calib/register_value.h: UncompMag carries
// register 23, so a mag fit is relative to it); nothing is written when any
// result is refused.
Outcome applyCalibration(Client& client, const std::string& path, const ApplyCalOptions& options = {});

}  // namespace vn::ctl
