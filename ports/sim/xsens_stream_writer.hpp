// The simulated AHRS as a raw Xsens MT stream (ahrs/mt.bin): one MTData2
// Xbus frame per attitude.csv sample (100 Hz), built with hal/xsens's
// writer, as an MTi with a GNSS time source sends it:
//   PacketCounter | SampleTimeFine | UtcTime (flags 0x07: UTC valid) | Quaternion
//   (float32, ENU, sensor = body frame B).
// SampleTimeFine starts at a fixed non-zero power-up count so that a reader
// relying on it (not on UtcTime) would show; UtcTime = GPST - leap seconds.
#pragma once
#include <string>

#include "ports/sim/pose_sensors.hpp"

namespace skyray::sim {

/// Returns the number of frames written, -1 if the file cannot be written.
long write_xsens_stream(const std::string& path, const Trajectory& traj, const PoseOutputSpec& spec);

}  // namespace skyray::sim
