#include "ports/streams/velodyne_capture_frames.hpp"

#include "hal/app/velodyne_frame_source.hpp"
#include "hal/velodyne/model_detector.hpp"
#include "ports/posix/pcap_replay_port.hpp"

namespace skyray::ports {

struct VelodyneCaptureFrameReader::Impl {
  std::string path;
  std::unique_ptr<PcapReplayPort> port;
  std::unique_ptr<hal::VelodyneFrameSource<kCaptureFramePoints>> source;
  std::vector<std::uint8_t> buf = std::vector<std::uint8_t>(65536);
  bool ended = false;
  bool reported = false;  // end-of-stream warnings written
  bool have_pending = false;
  double pending_t_s = 0.0;
  std::vector<LidarPoint> pending;
  std::vector<float> pending_times;  // firing time of each pending point after pending_t_s
  std::uint32_t wrong_size = 0;
  std::uint64_t first_bad_offset = 0;
  Status first_bad_status = Status::kOk;
  // The packet timing tells the models apart; a yaml model that disagrees
  // would build every point with the wrong laser table.
  hal::VelodyneModel configured = hal::VelodyneModel::kUnknown;
  hal::VelodyneModelDetector detector;
  bool model_mismatch = false;
  std::uint64_t mismatch_offset = 0;

  void take_frame() {
    pending.resize(source->frame_size());
    source->copy_frame(pending.data(), pending.size());
    pending_times.resize(source->frame_size());
    source->copy_frame_times(pending_times.data(), pending_times.size());
    pending_t_s = source->frame_time_gpst_s();
    have_pending = true;
  }
};

VelodyneCaptureFrameReader::VelodyneCaptureFrameReader() = default;
VelodyneCaptureFrameReader::~VelodyneCaptureFrameReader() = default;

std::uint32_t VelodyneCaptureFrameReader::frames() const { return impl_ ? impl_->source->stats().frames : 0; }
std::uint32_t VelodyneCaptureFrameReader::bad_packets() const {
  return impl_ ? impl_->source->stats().bad_packets : 0;
}

bool VelodyneCaptureFrameReader::open(const std::string& path, const std::string& model, ParseError* err) {
  warnings_.clear();
  hal::VelodyneModel m;
  if (model == "HDL-32E") m = hal::VelodyneModel::kHdl32e;
  else if (model == "VLP-16") m = hal::VelodyneModel::kVlp16;
  else return fail(err, path, 0, "lidar.model", "expected HDL-32E or VLP-16, got '" + model + "'");
  impl_ = std::make_unique<Impl>();
  impl_->path = path;
  impl_->configured = m;
  impl_->source = std::make_unique<hal::VelodyneFrameSource<kCaptureFramePoints>>();
  const hal::LaserCalibration cal =
      m == hal::VelodyneModel::kVlp16 ? hal::default_vlp16_calibration() : hal::default_hdl32e_calibration();
  if (impl_->source->init(m, cal, hal::VelodyneDecoderConfig{}) != Status::kOk)
    return fail(err, path, 0, "", "internal error: Velodyne laser table");
  impl_->port = std::make_unique<PcapReplayPort>(
      PcapReplayConfig{path, hal::kVelodyneDataPort, PcapReplayConfig::Pacing::kFast});
  if (!impl_->port->open()) return fail(err, path, 0, "", "byte offset 0: " + impl_->port->error());
  const bool have_frame = fill();
  if (impl_->model_mismatch)
    return fail(err, path, 0, "lidar.model",
                "byte offset " + std::to_string(impl_->mismatch_offset) + ": dataset.yaml says " + model +
                    ", but the packet timing is " + (model == "VLP-16" ? "an HDL-32E's" : "a VLP-16's"));
  if (!have_frame) {
    if (impl_->port->capture_status() != Status::kOk)
      return fail(err, path, 0, "",
                  "byte offset " + std::to_string(impl_->port->offset()) + ": not a readable pcap/pcapng capture (" +
                      to_string(impl_->port->capture_status()) + ")");
    return fail(err, path, 0, "", "no Velodyne revolution in the capture (data packets to UDP port 2368)");
  }
  return true;
}

bool VelodyneCaptureFrameReader::fill() {
  Impl& s = *impl_;
  while (!s.have_pending && !s.ended) {
    const ReadChunk c = s.port->read(s.buf.data(), s.buf.size(), 0);
    if (c.status == PortStatus::kEnd || c.status == PortStatus::kError) {
      if (c.status == PortStatus::kError || s.port->ended_inside_record())
        warnings_.push_back(s.path + ": byte offset " + std::to_string(s.port->offset()) +
                            ": broken capture record (truncated or corrupted); LiDAR frames after it are missing");
      s.ended = true;
      if (s.source->flush()) s.take_frame();
      break;
    }
    if (c.status != PortStatus::kOk) continue;
    if (c.size != hal::kVelodyneDataPacketBytes) {
      ++s.wrong_size;
      continue;
    }
    if (s.detector.model() == hal::VelodyneModel::kUnknown &&
        s.detector.feed(s.buf.data(), c.size) != hal::VelodyneModel::kUnknown && s.detector.model() != s.configured) {
      s.model_mismatch = true;
      s.mismatch_offset = s.port->offset();
      s.ended = true;
      break;
    }
    bool ready = false;
    const Status st = s.source->add_packet(s.buf.data(), c.size, c.source_time_ns, &ready);
    if (st != Status::kOk && s.first_bad_status == Status::kOk) {
      s.first_bad_status = st;
      s.first_bad_offset = s.port->offset();
    }
    if (ready) s.take_frame();
  }
  if (s.ended && !s.reported) {
    s.reported = true;
    const auto& st = s.source->stats();
    if (s.first_bad_status != Status::kOk)
      warnings_.push_back(s.path + ": byte offset " + std::to_string(s.first_bad_offset) + ": " +
                          std::to_string(st.bad_packets + st.no_clock) + " Velodyne data packet(s) dropped (first: " +
                          to_string(s.first_bad_status) + ")");
    if (st.receive_clock)
      warnings_.push_back(s.path + ": the sensor clock is " + std::to_string(st.sensor_clock_offset_s) +
                          " s from the capture clock (not synchronised to UTC): frames are placed on the capture "
                          "clock (first packet's stamp + sensor time since)");
    if (st.gaps > 0)
      warnings_.push_back(s.path + ": " + std::to_string(st.gaps) +
                          " time gap(s) of more than 20 ms between data packets; the revolution in progress at each "
                          "was dropped");
    if (st.truncated_points > 0)
      warnings_.push_back(s.path + ": " + std::to_string(st.truncated_points) + " points beyond " +
                          std::to_string(kCaptureFramePoints) + " per revolution dropped");
  }
  return s.have_pending;
}

bool VelodyneCaptureFrameReader::peek(double* t_s) {
  if (!impl_ || !fill()) return false;
  *t_s = impl_->pending_t_s;
  return true;
}

bool VelodyneCaptureFrameReader::next(double* t_s, std::vector<LidarPoint>* points, std::vector<float>* times) {
  if (!impl_ || !fill()) return false;
  *t_s = impl_->pending_t_s;
  points->swap(impl_->pending);
  if (times != nullptr) times->swap(impl_->pending_times);
  impl_->have_pending = false;
  return true;
}

}  // namespace skyray::ports
