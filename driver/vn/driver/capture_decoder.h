// Decodes a raw capture - the serial bytes `vn-driver --raw-log` recorded -
// with the parser and message builder the driver streams with, so a capture
// reads exactly as the live driver would have published it:
//
//   CaptureDecoder decoder;                 // prefix "VN200"
//   decoder.setText(stdout);                // one line per message, and/or
//   decoder.openLcmLog("run.lcm");          // the driver's LCM messages
//   auto status = decodeCaptureFile("capture.bin", decoder);
//   std::fputs(decoder.statsText().c_str(), stderr);
//
// Every message the StreamParser finds is reported: binary packets (decoded;
// one LCM message per channel, docs/channels.md), VectorNav ASCII, NMEA and
// TSS1 lines (text only: the driver publishes no message for them).  A
// packet that failed its CRC is counted, never output.
//
// A capture has no host receive times: utime and the log event time stamps
// are the packet's TimeStartup in µs (the latest one for a packet without
// it), time.has_host_time is false.
//
// feed() runs at the parser's speed and allocates nothing per message (the
// encode buffer and the log event are reused; text goes through stdio).
#pragma once
#include <array>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <span>
#include <string>

#include "vn/protocol/status.h"
#include "vn/protocol/stream_parser.h"

namespace vn::driver {

using protocol::Result;
using protocol::Status;

// The driver's data channels, in the order of CaptureStats::published.
inline constexpr std::array<const char*, 6> kDataChannelSuffixes = {"IMU", "GNSS", "GNSS_SATINFO",
                                                                     "GNSS_RAW", "INS", "TIME"};

struct CaptureStats {
  // Bytes, messages per kind, CRC/checksum failures, bytes discarded, resyncs.
  protocol::StreamStats parser;
  // Intact binary packets (CRC good) whose payload would not decode.
  std::uint64_t binary_decode_failures = 0;
  // Messages per driver channel (kDataChannelSuffixes order).
  std::array<std::uint64_t, kDataChannelSuffixes.size()> published{};
};

struct CaptureDecoderOptions {
  // Channel prefix of the LCM messages: <prefix>_IMU, ...  Default "VN200".
  std::string prefix = "VN200";
  // device_time_t.binary_output of the messages (1-3), 0 unknown.  Default 0.
  std::int8_t binary_output = 0;
  // <prefix>_TIME for every packet with a time field, as vn-driver
  // --time-every-packet publishes; by default only for a packet that makes
  // no IMU/GNSS/INS message, as vn-driver publishes (driver_runtime.cc).
  bool time_for_every_packet = false;
};

class CaptureDecoder {
 public:
  explicit CaptureDecoder(CaptureDecoderOptions options = {});
  CaptureDecoder(CaptureDecoder&&) noexcept;
  CaptureDecoder& operator=(CaptureDecoder&&) noexcept;
  ~CaptureDecoder();

  // One text line per message to `out` (not owned); null: no text.
  void setText(std::FILE* out);
  // Writes the LCM messages to a new LCM log at `path` (lcm-logplayer,
  // lcm-spy); the error names the path.
  Status openLcmLog(const std::string& path);

  // The next bytes of the capture, cut anywhere.
  void feed(std::span<const std::uint8_t> bytes);
  // End of the capture: bytes still pending count as discarded; the LCM log
  // and text are flushed.  Error when a write failed.
  Status finish();

  const CaptureStats& stats() const;
  // Counters as text, one "name: value" per line.
  std::string statsText() const;

 private:
  struct State;
  std::unique_ptr<State> s_;
};

// Feeds the whole file at `path` (read in 64 KiB blocks) and finish()es.
Status decodeCaptureFile(const std::string& path, CaptureDecoder& decoder);

}  // namespace vn::driver
