// The NMEA 0183 sentences and TSS1 of registers 101/102 (manual 5.2.14-15,
// 7.3) built from what the device knows: GNSS-sourced ones from the GNSS
// receiver's solution (group 4 quantities), INS-sourced ones from the onboard
// filter (groups 1/2/5/6).  Talker GP (register Mode must be zero).
// Conventions the manual leaves open are in docs/manual-errata.md (vn-sim
// outputs): heave up-positive in PASHR and TSS1, altitude without a geoid.
#pragma once

#include <cstddef>
#include <span>

#include "vn/protocol/nmea.h"
#include "vn/protocol/nmea_output.h"
#include "vn/protocol/status.h"
#include "vn/protocol/tss1.h"
#include "vn/sim/device_snapshot.h"

namespace vn::sim {

namespace nmea = protocol::nmea;

nmea::Rmc rmcSentence(const DeviceSnapshot& s, nmea::DataSource source);
nmea::Gga ggaSentence(const DeviceSnapshot& s, nmea::DataSource source);
nmea::Gll gllSentence(const DeviceSnapshot& s, nmea::DataSource source);
nmea::Gsa gsaSentence(const DeviceSnapshot& s);
nmea::SkyView gsvSkyView(const DeviceSnapshot& s);
nmea::Hdg hdgSentence(const DeviceSnapshot& s);
nmea::Hdt hdtSentence(const DeviceSnapshot& s);
nmea::Ths thsSentence(const DeviceSnapshot& s);
nmea::Vtg vtgSentence(const DeviceSnapshot& s, nmea::DataSource source);
nmea::Zda zdaSentence(const DeviceSnapshot& s, nmea::DataSource source);
nmea::Pashr pashrSentence(const DeviceSnapshot& s);
protocol::tss1::Tss1 tss1Sentence(const DeviceSnapshot& s);

// The text of one Message Selection bit (several lines for GSA/GSV when the
// satellites need them), "$" to "\r\n".  Errors: a value out of its field's
// range (e.g. TSS1 heave beyond 99.99 m), `out` too small.
protocol::Result<std::size_t> formatNmeaOutput(nmea::OutputMessage message, const DeviceSnapshot& s,
                                               std::span<char> out);

}  // namespace vn::sim
