// What the command processor asks when a host reads a measurement register
// ($VNRRG,08 ... $VNRRG,240): the register's fields as the device would print
// them now.  The output side implements it (OutputGenerator) so that a read
// and the async output of the same quantity carry the same values.
#pragma once

#include "vn/protocol/ascii_message.h"

namespace vn::sim {

class MeasurementSource {
 public:
  virtual ~MeasurementSource() = default;
  // Writes the fields of measurement register `id` (after the register ID)
  // into `writer`.  Returns false when `id` is not a measurement register
  // this source knows, leaving `writer` untouched.
  virtual bool writeRegisterFields(int id, protocol::ascii::LineWriter& writer) = 0;
};

}  // namespace vn::sim
