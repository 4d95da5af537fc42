// Finding a register from what a user types: its number ("23") or any of its
// names, ignoring case and separators ("MagnetometerCompensation",
// "magnetometer-compensation").  An unknown one is refused with the closest
// name the catalogue has.
#pragma once
#include <string>
#include <string_view>

#include "vn/ctl/outcome.h"
#include "vn/protocol/register_catalogue.h"

namespace vn::ctl {

// Never null on success.  Failure (kUsage) names what was typed and a
// suggestion ("unknown register 'MagnetometerCompensaton'; did you mean
// MagnetometerCompensation (23)?").
Expected<const protocol::RegisterSpec*> resolveRegister(std::string_view text);

// "23 MagnetometerCompensation (Magnetometer Compensation)".
std::string registerTitle(const protocol::RegisterSpec& spec);

// The register short name closest to `text` (case-insensitive edit
// distance, separators ignored), or "" when nothing is within a third of the
// length.
std::string closestRegisterName(std::string_view text);
// The same for a field; every field equally close is named ("b0, b1 or b2").
std::string closestFieldName(const protocol::RegisterSpec& spec, std::string_view text);

}  // namespace vn::ctl
