// The async ASCII payload of each output type (register 6) built from what
// the device knows (a binary::BinaryOutput), so the async output, a read of
// the measurement register and a binary packet carry the same values.  One
// mapping per type; docs/manual-errata.md (vn-sim outputs) lists the choices
// the manual leaves open (INS attitude uncertainty, YIA frame).
#pragma once

#include "vn/protocol/async_ascii.h"
#include "vn/protocol/binary_output.h"
#include "vn/sim/delta_integrator.h"

namespace vn::sim {

namespace ascii = protocol::ascii;
using protocol::binary::BinaryOutput;

ascii::YawPitchRoll yprPayload(const BinaryOutput& o);
ascii::Quaternion quaternionPayload(const BinaryOutput& o);
ascii::QuaternionMagAccelRate qmrPayload(const BinaryOutput& o);
ascii::DirectionCosineMatrix dcmPayload(const BinaryOutput& o);
ascii::Magnetic magPayload(const BinaryOutput& o);
ascii::Acceleration accelPayload(const BinaryOutput& o);
ascii::AngularRate gyroPayload(const BinaryOutput& o);
ascii::MagAccelRate marPayload(const BinaryOutput& o);
ascii::YprMagAccelRate ymrPayload(const BinaryOutput& o);
ascii::YprBodyAccelRate ybaPayload(const BinaryOutput& o);
ascii::YprInertialAccelRate yiaPayload(const BinaryOutput& o);
ascii::ImuMeasurements imuPayload(const BinaryOutput& o);
ascii::GnssLla gpsPayload(const BinaryOutput& o);
ascii::GnssEcef gpePayload(const BinaryOutput& o);
ascii::InsLla insPayload(const BinaryOutput& o);
ascii::InsEcef inePayload(const BinaryOutput& o);
ascii::InsStateLla islPayload(const BinaryOutput& o);
ascii::InsStateEcef isePayload(const BinaryOutput& o);
ascii::DeltaThetaVelocity dtvPayload(const DeltaOutput& delta);
ascii::Heave hvePayload(const BinaryOutput& o);

// The payload of `type`; `delta` is used by DTV only.
ascii::AsyncPayload asyncPayload(ascii::AsyncType type, const BinaryOutput& o, const DeltaOutput& delta);

}  // namespace vn::sim
