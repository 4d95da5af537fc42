// vnctl: registers and commands of a VN-200, through a running vn-driver
// (LCM) or straight to its serial port.  Flags, the transport, confirmation
// and the monitor's screen; the logic is libvn_ctl's.
#include <CLI/CLI.hpp>
#include <lcm/lcm-cpp.hpp>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "vn/ctl/commands.h"
#include "vn/ctl/decode.h"
#include "vn/ctl/monitor.h"
#include "vn/ctl/transport.h"
#include "vn/driver/device_session.h"
#include "vn/protocol/partial_on_signal.h"

namespace {

using vn::ctl::Exit;
using vn::ctl::Outcome;

std::atomic<bool> g_stop{false};
void onSignal(int) { g_stop = true; }

int finish(const Outcome& o) {
  if (!o.text.empty()) std::fwrite(o.text.data(), 1, o.text.size(), stdout);
  std::fflush(stdout);
  if (o.exit != Exit::kOk) std::fprintf(stderr, "vnctl: %s\n", o.message.c_str());
  return vn::ctl::exitCode(o.exit);
}

int fail(Exit exit, const std::string& message) { return finish(Outcome{exit, {}, message}); }

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "vnctl: reads and writes VN-200 registers and sends its commands, through a running vn-driver over LCM\n"
      "(the default) or straight to the serial port with --port when no driver runs.  Every value is checked\n"
      "against the register catalogue before anything is sent, and every write is read back and compared.\n"
      "Writes through vn-driver need the driver started with --allow-writes."};
  app.footer(
      "Examples:\n"
      "  vnctl info\n"
      "  vnctl read 23            vnctl read MagnetometerCompensation\n"
      "  vnctl write MagnetometerCompensation 1 0 0 0 1 0 0 0 1 0 0 0\n"
      "  vnctl dump > vn200.yaml; vnctl load vn200.yaml --dry-run; vnctl load vn200.yaml\n"
      "  vnctl --port /dev/ttyUSB0 info\n\n"
      "Exit codes: 0 ok; 1 bad usage or input, or refused (nothing sent); 2 no driver or device answered;\n"
      "3 the device answered with an error; 4 a write reads back different.");
  app.require_subcommand(1);
  vn::ctl::LcmOptions lcm_options;
  vn::ctl::PortOptions port_options;
  int timeout_ms = 2000;
  app.add_option("--prefix", lcm_options.prefix, "Channel prefix of the driver: <prefix>_REG_REQ, ...")
      ->capture_default_str();
  app.add_option("--lcm-url", lcm_options.url, "LCM URL (default: $LCM_DEFAULT_URL or LCM's default)");
  app.add_option("--timeout", timeout_ms, "Least wait for the driver's reply [ms]; writes, saves and resets add the device's own time")->capture_default_str()
      ->check(CLI::Range(100, 600000));
  app.add_option("--port", port_options.port, "Talk to the device on this serial port directly (no driver running)");
  app.add_option("--baud", port_options.baud, "With --port: the baud to try first (then autobaud); default 115200");

  std::string reg;
  std::vector<std::string> values;
  std::string path;
  std::string flag_value;
  bool dry_run = false, yes = false, save_after = false, force = false, once = false, recorded_with_current = false;

  auto* list = app.add_subcommand("list", "List every register: ID, name, rw/ro, fields");
  auto* info = app.add_subcommand("info", "Model, serial, firmware, hardware revision, baud and the configured outputs");
  auto* read = app.add_subcommand("read", "Read a register (by number or name) and show its typed fields and units");
  read->add_option("REG", reg, "Register number or name, e.g. 23 or MagnetometerCompensation")->required();
  auto* write = app.add_subcommand("write", "Write a register's fields (validated first), then read it back");
  write->add_option("REG", reg, "Register number or name")->required();
  write->add_option("VALUES", values, "Every field in the register's order (see `vnctl read REG`)")->required();
  auto* dump = app.add_subcommand("dump", "Every readable register as YAML on stdout");
  auto* load = app.add_subcommand("load", "Write back a dumped YAML file: only the registers that differ");
  load->add_option("FILE", path, "YAML file written by `vnctl dump`")->required();
  load->add_flag("--dry-run", dry_run, "Print what would be written and send no write");
  auto* save = app.add_subcommand("save", "Write Settings ($VNWNV): save the registers to flash (~500 ms; keep still)");
  auto* reset = app.add_subcommand("reset", "Reset the device ($VNRST)");
  auto* factory = app.add_subcommand("factory-reset", "Restore factory settings ($VNRFS); asks for confirmation");
  factory->add_flag("--yes", yes, "Do not ask (needed when stdin is not a terminal)");
  auto* kmd = app.add_subcommand("kmd", "Known magnetic disturbance ($VNKMD): 1 present, 0 gone");
  kmd->add_option("PRESENT", flag_value, "1 or 0")->required();
  auto* kad = app.add_subcommand("kad", "Known acceleration disturbance ($VNKAD): 1 present, 0 gone");
  kad->add_option("PRESENT", flag_value, "1 or 0")->required();
  auto* sgb = app.add_subcommand("set-gyro-bias", "Set gyro bias ($VNSGB): copy the gyro bias estimate to register 74");
  auto* sfb = app.add_subcommand("set-filter-bias", "Set filter bias ($VNSFB): copy the filter bias estimates to register 74");
  auto* apply = app.add_subcommand("apply-cal", "Write registers 23/25/84 from a calibration result file, read back");
  apply->add_option("RESULT", path, "Result YAML written by vn-calib")->required();
  apply->add_flag("--save", save_after, "Write Settings afterwards, so the compensation survives a reset");
  apply->add_flag("--force", force, "Apply results whose verdict is not accept");
  apply->add_flag("--recorded-with-current", recorded_with_current,
                  "For a result without recorded_with: compose with registers 23/26 as the device holds them now");
  auto* monitor = app.add_subcommand("monitor", "Live view of the driver's channels (~2 Hz) and status; Ctrl-C exits");
  monitor->add_flag("--once", once, "Print one frame and exit");

  vn::ctl::DecodeOptions decode_options;
  auto* decode = app.add_subcommand("decode", "Decode a raw serial capture (vn-driver --raw-log): one line per message");
  decode->add_option("CAPTURE", path, "File of raw serial bytes")->required();
  decode->add_flag("--stats", decode_options.stats_only,
                   "Only the counts per message type, checksum failures and bytes discarded (full parser speed)");
  decode->add_option("--out", decode_options.lcm_log, "Also write the driver's LCM messages to this new LCM log");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 1;
  }
  lcm_options.timeout = std::chrono::milliseconds(timeout_ms);

  if (list->parsed()) return finish(vn::ctl::listRegisters());
  if (decode->parsed()) {
    decode_options.prefix = lcm_options.prefix;
    if (!decode_options.lcm_log.empty())
      vn::cli::removePartialOnSignal(vn::protocol::FileReplacement(decode_options.lcm_log));
    Outcome o = vn::ctl::decodeCapture(path, stdout, decode_options);
    std::fflush(stdout);
    return finish(o);
  }

  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  std::signal(SIGPIPE, SIG_IGN);

  if (monitor->parsed()) {
    if (!port_options.port.empty())
      return fail(Exit::kUsage, "monitor watches a running vn-driver's channels; drop --port");
    lcm::LCM lcm(lcm_options.url);
    if (!lcm.good()) return fail(Exit::kNoDevice, "cannot reach LCM at '" + lcm_options.url + "'");
    vn::ctl::Monitor view(lcm, lcm_options.prefix);
    const std::string status_channel = (lcm_options.prefix.empty() ? "" : lcm_options.prefix + "_") + "STATUS";
    // The driver publishes its status once a second.
    const auto wait = std::max(lcm_options.timeout, std::chrono::milliseconds(2500));
    const auto deadline = std::chrono::steady_clock::now() + wait;
    while (!g_stop && !view.hasStatus() && std::chrono::steady_clock::now() < deadline)
      view.poll(std::chrono::milliseconds(50));
    if (!view.hasStatus())
      return fail(Exit::kNoDevice, "no " + status_channel + " within " + std::to_string(wait.count() / 1000) + "." + std::to_string(wait.count() % 1000 / 100) +
                                       " s: is vn-driver running with this --prefix/--lcm-url?");
    if (once) {
      view.poll(std::chrono::milliseconds(600));  // the latest data of every channel
      return finish(Outcome::done(view.frame(vn::driver::hostMicros())));
    }
    while (!g_stop) {
      std::string frame = "\x1b[H\x1b[2J" + view.frame(vn::driver::hostMicros()) + "\n(Ctrl-C exits)\n";
      std::fwrite(frame.data(), 1, frame.size(), stdout);
      std::fflush(stdout);
      for (int i = 0; i < 10 && !g_stop; ++i) view.poll(std::chrono::milliseconds(50));
    }
    std::fputs("\n", stdout);
    return 0;
  }

  // Checks that send nothing come first, before any transport is opened.
  if (factory->parsed() && !yes) {
    if (!::isatty(STDIN_FILENO))
      return fail(Exit::kUsage, "factory-reset erases every setting: give --yes when stdin is not a terminal");
    std::fprintf(stderr, "Restore factory settings? Every register returns to its default and is saved. Type 'yes': ");
    std::string answer;
    std::getline(std::cin, answer);
    if (answer != "yes") return fail(Exit::kUsage, "factory-reset not confirmed: nothing sent");
  }
  if ((kmd->parsed() || kad->parsed()) && flag_value != "0" && flag_value != "1")
    return fail(Exit::kUsage, std::string(kmd->parsed() ? "kmd" : "kad") + " takes 1 (disturbance present) or 0 (gone); got '" +
                                  flag_value + "'");

  std::unique_ptr<vn::ctl::Transport> transport;
  if (!port_options.port.empty()) {
    auto opened = vn::ctl::PortTransport::open(port_options);
    if (!opened) return finish(Outcome::fail(opened.failure()));
    transport = std::move(*opened);
  } else {
    auto opened = vn::ctl::LcmTransport::open(lcm_options);
    if (!opened) return finish(Outcome::fail(opened.failure()));
    transport = std::move(*opened);
  }
  vn::ctl::Client client(*transport);

  if (info->parsed()) return finish(vn::ctl::info(client));
  if (read->parsed()) return finish(vn::ctl::readRegister(client, reg));
  if (write->parsed()) return finish(vn::ctl::writeRegister(client, reg, values));
  if (dump->parsed()) return finish(vn::ctl::dump(client));
  if (load->parsed()) return finish(vn::ctl::load(client, path, {dry_run}));
  if (save->parsed()) return finish(vn::ctl::save(client));
  if (reset->parsed()) return finish(vn::ctl::reset(client));
  if (factory->parsed()) return finish(vn::ctl::factoryReset(client));
  if (kmd->parsed()) return finish(vn::ctl::knownMagneticDisturbance(client, flag_value));
  if (kad->parsed()) return finish(vn::ctl::knownAccelerationDisturbance(client, flag_value));
  if (sgb->parsed()) return finish(vn::ctl::setGyroBias(client));
  if (sfb->parsed()) return finish(vn::ctl::setFilterBias(client));
  if (apply->parsed()) return finish(vn::ctl::applyCalibration(client, path, {save_after, force, recorded_with_current}));
  return fail(Exit::kUsage, "no command given; see --help");
}
