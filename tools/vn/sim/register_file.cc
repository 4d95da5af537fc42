#include "vn/sim/register_file.h"

#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cstring>
#include <fstream>
#include <sstream>

#include "vn/protocol/file_replacement.h"

namespace vn::sim {

using protocol::ErrorCode;
using protocol::RegisterResult;
using protocol::RegisterStatus;
using protocol::RegisterValue;

RegisterFile::RegisterFile() { restoreFactory(); }

void RegisterFile::restoreFactory() {
  values_ = {};
  for (const auto& spec : protocol::allRegisters()) {
    values_[spec.id] = protocol::factoryDefault(spec);
    if (perPort(spec.id)) values_[256 + spec.id] = protocol::factoryDefault(spec);
  }
}

const RegisterValue& RegisterFile::get(int id, SerialPort port) const { return *values_[slot(id, port)]; }

RegisterResult<RegisterValue> RegisterFile::read(int id, SerialPort port) const {
  auto spec = protocol::lookupRegister(id);
  if (!spec) return spec.error();
  RegisterValue value = get(id, port);
  // The optional serial-port parameter is echoed only when a command gave it.
  if (perPort(id)) value.resize(value.spec().requiredFields());
  return value;
}

RegisterResult<RegisterValue> RegisterFile::write(int id, std::string_view parameters, SerialPort port) {
  auto spec = protocol::lookupRegister(id);
  if (!spec) return spec.error();
  auto value = protocol::parseWrite(**spec, parameters);
  if (!value) return value.error();
  SerialPort target = port;
  if (perPort(id) && value->size() > value->spec().requiredFields()) {
    target = value->integer(value->size() - 1) == 2 ? SerialPort::kTwo : SerialPort::kOne;
  }
  if (id == 33) {
    // Synchronization Status: writing zero resets a counter, any other value
    // leaves it as it is; SyncInTime cannot be written (manual 5.3.1).
    RegisterValue current = get(id);
    for (const char* counter : {"SyncInCount", "SyncOutCount"}) {
      int i = protocol::fieldIndex(current.spec(), counter);
      if (i >= 0 && value->integer(static_cast<std::size_t>(i)) == 0) current.setInteger(static_cast<std::size_t>(i), 0);
    }
    values_[id] = current;
    return current;
  }
  RegisterValue stored = *value;
  if (perPort(id)) stored.resize(stored.spec().requiredFields());
  values_[slot(id, target)] = stored;
  return value;
}

void RegisterFile::set(const RegisterValue& value, SerialPort port) { values_[slot(value.spec().id, port)] = value; }

protocol::Status RegisterFile::save(const std::string& path) const {
  std::ostringstream text;
  text << "# vn-sim non-volatile settings: <register id>[@<serial port>],<parameters as $VNWRG takes them>\n";
  for (const auto& spec : protocol::allRegisters()) {
    if (!spec.writable()) continue;
    for (SerialPort port : {SerialPort::kOne, SerialPort::kTwo}) {
      if (port == SerialPort::kTwo && !perPort(spec.id)) continue;
      text << int(spec.id);
      if (perPort(spec.id)) text << '@' << static_cast<int>(port);
      text << ',' << protocol::formatAsciiFields(get(spec.id, port)) << '\n';
    }
  }
  return protocol::replaceFile(path, text.str());
}

protocol::Result<bool> RegisterFile::load(const std::string& path) {
  std::ifstream in(path);
  if (!in) {
    if (::access(path.c_str(), F_OK) != 0) return false;
    return protocol::Status::Error("cannot read " + path + ": " + std::strerror(errno));
  }
  RegisterFile loaded = *this;
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty() || line[0] == '#') continue;
    auto where = [&] { return path + ":" + std::to_string(line_no) + ": "; };
    std::size_t comma = line.find(',');
    if (comma == std::string::npos) return protocol::Status::Error(where() + "expected <id>,<parameters>");
    std::string_view key(line.data(), comma);
    int port_number = 1;
    if (std::size_t at = key.find('@'); at != std::string_view::npos) {
      auto [p, ec] = std::from_chars(key.data() + at + 1, key.data() + key.size(), port_number);
      if (ec != std::errc() || p != key.data() + key.size() || (port_number != 1 && port_number != 2))
        return protocol::Status::Error(where() + "serial port after '@' must be 1 or 2");
      key = key.substr(0, at);
    }
    int id = -1;
    auto [p, ec] = std::from_chars(key.data(), key.data() + key.size(), id);
    if (ec != std::errc() || p != key.data() + key.size())
      return protocol::Status::Error(where() + "register id '" + std::string(key) + "' is not a number");
    const auto* spec = protocol::findRegister(id);
    if (!spec || !spec->writable())
      return protocol::Status::Error(where() + "register " + std::string(key) + " is not a writable register");
    auto value = protocol::parseAsciiFields(*spec, std::string_view(line).substr(comma + 1));
    if (!value) return protocol::Status::Error(where() + value.message());
    if (auto valid = protocol::validate(*value); !valid) return protocol::Status::Error(where() + valid.message());
    loaded.set(*value, port_number == 2 ? SerialPort::kTwo : SerialPort::kOne);
  }
  *this = loaded;
  return true;
}

}  // namespace vn::sim
