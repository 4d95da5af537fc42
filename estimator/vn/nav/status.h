// The navigation library reports errors with the protocol library's Status and
// Result (vn/protocol/status.h): one error type across vnstack.
#pragma once

#include "vn/protocol/status.h"

namespace vn::nav {

using vn::protocol::Result;
using vn::protocol::Status;

}  // namespace vn::nav
