#include "vn/driver/capture_decoder.h"

#include <lcm/eventlog.h>

#include <cerrno>
#include <cstring>
#include <vector>

#include "vn/driver/message_builder.h"
#include "vn/protocol/binary_output.h"
#include "vn/protocol/parsed_packet.h"

namespace vn::driver {

namespace bin = protocol::binary;

struct CaptureDecoder::State {
  CaptureDecoderOptions options;
  protocol::StreamParser parser;
  MessageBuilder builder;
  bin::BinaryOutput decoded;
  CaptureStats stats;
  std::FILE* text = nullptr;
  lcm_eventlog_t* log = nullptr;
  bool write_failed = false;
  std::int64_t eventnum = 0;
  std::int64_t last_utime = 0;
  std::array<std::string, kDataChannelSuffixes.size()> channels;
  // Grows to the largest message once, then reused.
  std::vector<std::uint8_t> encoded = std::vector<std::uint8_t>(65536);

  ~State() {
    if (log != nullptr) lcm_eventlog_destroy(log);
  }

  template <typename M>
  void output(std::size_t index, const M& msg) {
    ++stats.published[index];
    if (log == nullptr) return;
    const int size = msg.getEncodedSize();
    if (static_cast<std::size_t>(size) > encoded.size()) encoded.resize(static_cast<std::size_t>(size));
    if (msg.encode(encoded.data(), 0, size) != size) {
      write_failed = true;
      return;
    }
    lcm_eventlog_event_t event{};
    event.eventnum = eventnum++;
    event.timestamp = last_utime;
    event.channellen = static_cast<std::int32_t>(channels[index].size());
    event.datalen = size;
    event.channel = channels[index].data();
    event.data = encoded.data();
    if (lcm_eventlog_write_event(log, &event) != 0) write_failed = true;
  }

  void textLine(const char* kind, std::span<const std::uint8_t> bytes) {
    if (text == nullptr) return;
    std::size_t n = bytes.size();
    while (n > 0 && (bytes[n - 1] == '\r' || bytes[n - 1] == '\n')) --n;
    if (std::fprintf(text, "%s %.*s\n", kind, static_cast<int>(n), reinterpret_cast<const char*>(bytes.data())) < 0)
      write_failed = true;
  }

  void binary(const protocol::Message& m) {
    const Status status = protocol::decodeParsedPacket(m, decoded);
    if (!status.ok()) {
      ++stats.binary_decode_failures;
      if (text != nullptr && std::fprintf(text, "binary %zu bytes, not decodable: %s\n", m.bytes.size(),
                                          status.message().c_str()) < 0)
        write_failed = true;
      return;
    }
    const bool has_startup = decoded.present.has(bin::Group::kTime, bin::time::kTimeStartup);
    if (has_startup) last_utime = static_cast<std::int64_t>(decoded.time.startup_ns / 1000);
    MessageSet set = builder.build(decoded, last_utime);
    // The driver's VN200_TIME rule: the time block is in every other message already.
    if (set.has(Message::kTiming) && !options.time_for_every_packet && !(set == MessageSet{}.add(Message::kTiming)))
      set.bits = static_cast<std::uint8_t>(set.bits & ~static_cast<std::uint8_t>(Message::kTiming));
    if (text != nullptr) {
      if (has_startup)
        std::fprintf(text, "binary %zu bytes, startup_ns %llu ->", m.bytes.size(),
                     static_cast<unsigned long long>(decoded.time.startup_ns));
      else
        std::fprintf(text, "binary %zu bytes ->", m.bytes.size());
      for (std::size_t i = 0; i < kDataChannelSuffixes.size(); ++i)
        if ((set.bits >> i) & 1u) std::fprintf(text, " %s", channels[i].c_str());
      if (std::fputc('\n', text) == EOF) write_failed = true;
    }
    // Message bit i is data channel i (message_builder.h's Message order).
    if (set.has(Message::kImu)) output(0, builder.imu());
    if (set.has(Message::kGnss)) output(1, builder.gnss());
    if (set.has(Message::kGnssSatInfo)) output(2, builder.gnssSatInfo());
    if (set.has(Message::kGnssRaw)) output(3, builder.gnssRaw());
    if (set.has(Message::kIns)) output(4, builder.ins());
    if (set.has(Message::kTiming)) output(5, builder.timing());
  }

  void message(const protocol::Message& m) {
    switch (m.kind) {
      case protocol::MessageKind::kBinary: binary(m); break;
      case protocol::MessageKind::kAsciiVn: textLine("ascii", m.bytes); break;
      case protocol::MessageKind::kNmea: textLine("nmea", m.bytes); break;
      case protocol::MessageKind::kTss1: textLine("tss1", m.bytes); break;
    }
  }
};

CaptureDecoder::CaptureDecoder(CaptureDecoderOptions options) : s_(std::make_unique<State>()) {
  s_->options = std::move(options);
  s_->builder.setBinaryOutput(s_->options.binary_output);
  const std::string p = s_->options.prefix.empty() ? "" : s_->options.prefix + "_";
  for (std::size_t i = 0; i < kDataChannelSuffixes.size(); ++i) s_->channels[i] = p + kDataChannelSuffixes[i];
}
CaptureDecoder::CaptureDecoder(CaptureDecoder&&) noexcept = default;
CaptureDecoder& CaptureDecoder::operator=(CaptureDecoder&&) noexcept = default;
CaptureDecoder::~CaptureDecoder() = default;

void CaptureDecoder::setText(std::FILE* out) { s_->text = out; }

Status CaptureDecoder::openLcmLog(const std::string& path) {
  if (s_->log != nullptr) lcm_eventlog_destroy(s_->log);
  s_->log = lcm_eventlog_create(path.c_str(), "w");
  if (s_->log == nullptr)
    return Status::Error("cannot create the LCM log '" + path + "': " + std::strerror(errno) +
                         "; give a writable path");
  return Status::Ok();
}

void CaptureDecoder::feed(std::span<const std::uint8_t> bytes) {
  State& s = *s_;
  while (auto m = s.parser.next(bytes)) s.message(*m);
  s.stats.parser = s.parser.stats();
}

Status CaptureDecoder::finish() {
  s_->parser.reset();  // a message cut by the end of the capture
  s_->stats.parser = s_->parser.stats();
  if (s_->text != nullptr && std::fflush(s_->text) != 0) s_->write_failed = true;
  if (s_->log != nullptr && std::fflush(s_->log->f) != 0) s_->write_failed = true;
  if (s_->write_failed) return Status::Error("writing the decoded output failed (disk full or output closed?)");
  return Status::Ok();
}

const CaptureStats& CaptureDecoder::stats() const { return s_->stats; }

std::string CaptureDecoder::statsText() const {
  const CaptureStats& c = s_->stats;
  const protocol::StreamStats& p = c.parser;
  std::string out;
  auto line = [&out](const std::string& name, std::uint64_t value) {
    out += name + ": " + std::to_string(value) + "\n";
  };
  line("bytes", p.bytes_received);
  line("bytes discarded", p.bytes_discarded);
  line("resyncs", p.resyncs);
  line("binary CRC failures", p.binary_crc_failures);
  line("binary packets unframed (swallowed the next sync byte)", p.binary_unframed);
  line("ASCII checksum failures", p.ascii_checksum_failures);
  for (int k = 0; k < protocol::kMessageKindCount; ++k)
    line(std::string(protocol::messageKindName(static_cast<protocol::MessageKind>(k))) + " messages",
         p.messages[static_cast<std::size_t>(k)]);
  line("binary packets not decodable", c.binary_decode_failures);
  for (std::size_t i = 0; i < kDataChannelSuffixes.size(); ++i) line(s_->channels[i] + " messages", c.published[i]);
  return out;
}

Status decodeCaptureFile(const std::string& path, CaptureDecoder& decoder) {
  std::FILE* in = std::fopen(path.c_str(), "rb");
  if (in == nullptr)
    return Status::Error("cannot open the capture '" + path + "': " + std::strerror(errno) +
                         "; give a file written by vn-driver --raw-log");
  std::vector<std::uint8_t> block(65536);
  std::size_t n = 0;
  while ((n = std::fread(block.data(), 1, block.size(), in)) > 0) decoder.feed({block.data(), n});
  const bool failed = std::ferror(in) != 0;
  std::fclose(in);
  if (failed) return Status::Error("reading the capture '" + path + "' failed");
  return decoder.finish();
}

}  // namespace vn::driver
