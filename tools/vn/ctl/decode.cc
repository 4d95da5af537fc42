#include "vn/ctl/decode.h"

#include <chrono>

#include "vn/driver/capture_decoder.h"
#include "vn/protocol/file_replacement.h"

#include <optional>

namespace vn::ctl {

Outcome decodeCapture(const std::string& path, std::FILE* text, const DecodeOptions& options) {
  driver::CaptureDecoderOptions decoder_options;
  decoder_options.prefix = options.prefix;
  driver::CaptureDecoder decoder(decoder_options);
  if (!options.stats_only) decoder.setText(text);
  // --out takes its name only when the capture is decoded (vnctl main
  // removes the partial file on SIGINT/SIGTERM).
  std::optional<protocol::FileReplacement> out_file;
  if (!options.lcm_log.empty()) {
    out_file.emplace(options.lcm_log);
    if (auto s = out_file->checkFolder(); !s) return Outcome::fail({Exit::kUsage, s.message()});
    if (auto s = decoder.openLcmLog(out_file->partialPath()); !s) return Outcome::fail({Exit::kUsage, s.message()});
  }
  const auto start = std::chrono::steady_clock::now();
  auto status = driver::decodeCaptureFile(path, decoder);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!status) return Outcome::fail({Exit::kUsage, status.message()});
  std::string stats = decoder.statsText();
  if (options.stats_only) {
    const double bytes = static_cast<double>(decoder.stats().parser.bytes_received);
    char speed[96];
    std::snprintf(speed, sizeof speed, "decode time: %.3f s (%.1f MB/s)\n", seconds,
                  seconds > 0 ? bytes / seconds / 1e6 : 0.0);
    stats += speed;
  }
  if (out_file) {
    decoder = driver::CaptureDecoder();  // closes the LCM log before it takes its name
    if (auto s = out_file->commit(); !s) return Outcome::fail({Exit::kUsage, s.message()});
  }
  return Outcome::done(stats);
}

}  // namespace vn::ctl
