// skyray live --config live.yaml [--duration-s S]: the receiver loop of the
// ECU, on a host. UBX bytes in (serial / UDP / file) -> UbxDecoder -> SPP on
// every RAWX epoch with the ephemerides assembled from SFRBX -> NMEA GGA+RMC
// out (serial / UDP / file). Optional Velodyne (UDP / pcap) and Xsens
// (serial / file) inputs are decoded and counted only: the LiDAR NLOS
// pipeline of the paper (Algorithm 1) does not exist yet, so nothing here
// pretends to use them.
//
// Stops at the end of a file source, on SIGINT/SIGTERM, or after --duration-s.
// Every loop is bounded: one read per source per turn, with short timeouts.
#include "ports/cli/command_registry.hpp"

#include <signal.h>

#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "core/geo/wgs84.hpp"
#include "core/solver/spp_solver.hpp"
#include "core/time/gnss_time.hpp"
#include "hal/nmea/nmea_writer.hpp"
#include "hal/ubx/ubx_decoder.hpp"
#include "hal/velodyne/velodyne_types.hpp"
#include "hal/xsens/mtdata2.hpp"
#include "hal/xsens/xbus_framer.hpp"
#include "ports/common/fixed_fields.hpp"
#include "ports/posix/live_config.hpp"

namespace skyray::cli {
namespace {

volatile std::sig_atomic_t g_stop = 0;
extern "C" void on_stop_signal(int) { g_stop = 1; }

int usage(const char* msg) {
  if (msg != nullptr) std::fprintf(stderr, "skyray live: %s\n", msg);
  std::fprintf(stderr, "usage: skyray live --config live.yaml [--duration-s S]\n");
  return 2;
}

constexpr double kMpsToKnots = 3600.0 / 1852.0;
constexpr int kEphSlotsPerSat = 2;  // current + previous upload (a new toe can arrive before it is valid)

// UBX messages -> ephemeris table, SPP, NMEA. Memory: fixed tables sized by
// kMaxSatellites, allocated once at start.
class LivePipeline final : public hal::UbxMessageSink {
 public:
  LivePipeline(const ports::LiveConfig& cfg, hal::UbxDecoder* decoder, ports::BytePort* nmea_out)
      : cfg_(cfg), decoder_(decoder), out_(nmea_out), solver_(cfg.spp),
        table_(static_cast<std::size_t>(kMaxSatellites) * kEphSlotsPerSat), used_(table_.size(), false),
        sol_(std::make_unique<SppSolution>()) {
    fmt_.talker[0] = cfg.talker[0];
    fmt_.talker[1] = cfg.talker[1];
    compact_.reserve(table_.size());
  }

  void on_rawx(const hal::RawxMessage& m) override {
    // The 10-bit LNAV week is resolved against the receiver's own week.
    if (m.week != 0) decoder_->assembler().set_reference_week(m.week);
  }

  void on_ephemeris(const KeplerEphemeris& e) override {
    const int idx = e.sat.index();
    if (idx < 0) return;
    // Replace the older of the two slots of this satellite.
    std::size_t slot = static_cast<std::size_t>(idx) * kEphSlotsPerSat;
    if (used_[slot] && (!used_[slot + 1] || diff_s(table_[slot + 1].toe, table_[slot].toe) < 0.0)) ++slot;
    table_[slot] = e;
    used_[slot] = true;
    compact_.clear();
    for (std::size_t i = 0; i < table_.size(); ++i)
      if (used_[i]) compact_.push_back(table_[i]);
    ++ephemerides_;
  }
  void on_klobuchar(const KlobucharParams& p) override { ion_gps_ = p; }
  void on_klobuchar_bds(const KlobucharParams& p) override { ion_bds_ = p; }

  void on_obs_epoch(const ObsEpoch& epoch_in) override {
    ++epochs_;
    epoch_ = epoch_in;
    int m = 0;
    for (int i = 0; i < epoch_.n; ++i)
      if (system_bit(epoch_.sats[i].sat.sys) & cfg_.spp.systems) epoch_.sats[m++] = epoch_.sats[i];
    epoch_.n = m;
    NavView view;
    view.eph = Span<const KeplerEphemeris>(compact_.data(), compact_.size());
    view.ion_gps = ion_gps_;
    view.ion_bds = ion_bds_;
    solver_.solve(epoch_, view, Span<const MeasurementAdjust>(), sol_.get());
    if (sol_->status != Status::kOk) return;
    ++solved_;
    write_nmea(*sol_);
  }

  long epochs() const { return epochs_; }
  long solved() const { return solved_; }
  long sentences() const { return sentences_; }
  long write_errors() const { return write_errors_; }
  long ephemerides() const { return ephemerides_; }

 private:
  void write_nmea(const SppSolution& s) {
    const Geodetic g = ecef_to_geodetic(s.pos_ecef_m);
    hal::NmeaUtcTime utc;
    to_calendar(gpst_to_utc(s.time), &utc.year, &utc.month, &utc.day, &utc.hour, &utc.minute, &utc.second);
    hal::GgaFields gga;
    gga.utc = utc;
    gga.lat_deg = g.lat_rad * kRadToDeg;
    gga.lon_deg = g.lon_rad * kRadToDeg;
    gga.quality = 1;
    gga.num_sats = s.n_used;
    gga.hdop = s.dops.hdop;
    // No geoid model on board yet: altitude is the ellipsoidal height and the
    // separation field 0, so alt + sep is still the ellipsoidal height (NMEA 0183 GGA).
    gga.alt_msl_m = g.height_m;
    gga.geoid_sep_m = 0.0;
    hal::RmcFields rmc;
    rmc.utc = utc;
    rmc.valid = true;
    rmc.lat_deg = gga.lat_deg;
    rmc.lon_deg = gga.lon_deg;
    rmc.mode = 'A';
    if (s.velocity_ok) {
      const Eigen::Vector3d enu = ecef_to_enu_rotation(g) * s.vel_ecef_mps;
      rmc.speed_knots = std::hypot(enu.x(), enu.y()) * kMpsToKnots;
      double course = std::atan2(enu.x(), enu.y()) * kRadToDeg;
      if (course < 0.0) course += 360.0;
      rmc.course_deg = course;
    }
    char line[hal::kNmeaMaxSentence + 8];
    const Result<std::size_t> a = hal::write_gga(gga, fmt_, line, sizeof line);
    if (a.ok()) emit(line, a.value());
    const Result<std::size_t> b = hal::write_rmc(rmc, fmt_, line, sizeof line);
    if (b.ok()) emit(line, b.value());
  }
  void emit(const char* line, std::size_t n) {
    if (out_->write(line, n)) ++sentences_;
    else ++write_errors_;
  }

  const ports::LiveConfig& cfg_;
  hal::UbxDecoder* decoder_;
  ports::BytePort* out_;
  SppSolver solver_;
  hal::NmeaFormat fmt_;
  std::vector<KeplerEphemeris> table_;
  std::vector<bool> used_;
  std::vector<KeplerEphemeris> compact_;
  KlobucharParams ion_gps_, ion_bds_;
  ObsEpoch epoch_;
  std::unique_ptr<SppSolution> sol_;
  long epochs_ = 0, solved_ = 0, sentences_ = 0, write_errors_ = 0, ephemerides_ = 0;
};

}  // namespace

int run_live(int argc, char** argv) {
  std::string config_path;
  double duration_s = 0.0;
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--config" && i + 1 < argc) {
      config_path = argv[++i];
    } else if (a == "--duration-s" && i + 1 < argc) {
      if (!ports::parse_real(argv[++i], &duration_s) || !(duration_s > 0.0) || duration_s > 1e7)
        return usage("--duration-s takes seconds > 0");
    } else {
      return usage(("unknown or incomplete option " + a).c_str());
    }
  }
  if (config_path.empty()) return usage("--config is required");
  ports::LiveConfig cfg;
  std::string err;
  if (!ports::load_live_config(config_path, &cfg, &err)) {
    std::fprintf(stderr, "skyray live: %s\n", err.c_str());
    return 2;
  }
  auto gnss = ports::open_port(cfg.gnss, false, &err);
  if (!gnss) {
    std::fprintf(stderr, "skyray live: gnss: %s\n", err.c_str());
    return 2;
  }
  auto nmea = ports::open_port(cfg.nmea, true, &err);
  if (!nmea) {
    std::fprintf(stderr, "skyray live: nmea: %s\n", err.c_str());
    return 2;
  }
  std::unique_ptr<ports::BytePort> lidar, imu;
  if (cfg.lidar.kind != ports::PortSpec::Kind::kNone && !(lidar = ports::open_port(cfg.lidar, false, &err))) {
    std::fprintf(stderr, "skyray live: lidar: %s\n", err.c_str());
    return 2;
  }
  if (cfg.imu.kind != ports::PortSpec::Kind::kNone && !(imu = ports::open_port(cfg.imu, false, &err))) {
    std::fprintf(stderr, "skyray live: imu: %s\n", err.c_str());
    return 2;
  }

  g_stop = 0;
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);

  auto decoder = std::make_unique<hal::UbxDecoder>();
  LivePipeline pipeline(cfg, decoder.get(), nmea.get());
  decoder->set_sink(&pipeline);
  auto xbus = std::make_unique<hal::XbusFramer<hal::kXbusMaxDataBytes>>();
  std::vector<std::uint8_t> buf(65536);
  long lidar_data = 0, lidar_position = 0, lidar_other = 0, imu_packets = 0, imu_bad = 0;
  bool gnss_done = false, lidar_done = !lidar, imu_done = !imu;
  const std::int64_t start_ns = ports::monotonic_ns();
  const std::int64_t end_ns = duration_s > 0.0 ? start_ns + static_cast<std::int64_t>(duration_s * 1e9) : 0;
  const bool file_source = cfg.gnss.kind == ports::PortSpec::Kind::kFile;
  const int gnss_timeout_ms = (lidar || imu) ? 5 : 50;
  // Recorded side inputs (file / pcap) are read to their end; live ones stop with the GNSS input.
  const auto recorded = [](const ports::PortSpec& p) {
    return p.kind == ports::PortSpec::Kind::kFile || p.kind == ports::PortSpec::Kind::kPcap;
  };
  while (g_stop == 0) {
    if (gnss_done && (lidar_done || !recorded(cfg.lidar)) && (imu_done || !recorded(cfg.imu))) break;
    if (end_ns != 0 && ports::monotonic_ns() >= end_ns) break;
    if (!gnss_done) {
      const ports::ReadChunk c = gnss->read(buf.data(), buf.size(), gnss_timeout_ms);
      if (c.status == ports::PortStatus::kOk) decoder->feed(buf.data(), c.size);
      else if (c.status == ports::PortStatus::kEnd) gnss_done = true;
      else if (c.status == ports::PortStatus::kError) {
        std::fprintf(stderr, "skyray live: gnss: %s\n", gnss->error().c_str());
        return 1;
      }
    }
    // At most 64 datagrams per turn: the GNSS path must not starve behind the LiDAR.
    for (int k = 0; k < 64 && !lidar_done; ++k) {
      const ports::ReadChunk l = lidar->read(buf.data(), buf.size(), 0);
      if (l.status == ports::PortStatus::kEnd || l.status == ports::PortStatus::kError) lidar_done = true;
      if (l.status != ports::PortStatus::kOk) break;
      if (l.size == hal::kVelodyneDataPacketBytes) ++lidar_data;
      else if (l.size == hal::kVelodynePositionPacketBytes) ++lidar_position;
      else ++lidar_other;
    }
    if (!imu_done) {
      const ports::ReadChunk m = imu->read(buf.data(), buf.size(), 0);
      if (m.status == ports::PortStatus::kEnd || m.status == ports::PortStatus::kError) imu_done = true;
      std::size_t pos = 0;
      while (m.status == ports::PortStatus::kOk && pos < m.size) {
        hal::XbusFrame fr;
        bool ready = false;
        const std::size_t used = xbus->consume(buf.data() + pos, m.size - pos, fr, ready);
        pos += used;
        if (ready && fr.message_id == hal::kXbusMidMtData2) {
          hal::MtData2 d;
          if (hal::decode_mtdata2(fr.data, fr.size, d) == Status::kOk) ++imu_packets;
          else ++imu_bad;
        }
        if (used == 0) break;
      }
    }
  }
  if (file_source) decoder->flush();
  std::fprintf(stderr,
               "skyray live: %ld epochs, %ld solved, %ld NMEA sentences (%ld write errors), %ld ephemerides, "
               "%u UBX frames (%u bad checksum); lidar %ld data + %ld position packets (%ld other, counted only); "
               "imu %ld MTData2 (%ld bad, counted only)%s\n",
               pipeline.epochs(), pipeline.solved(), pipeline.sentences(), pipeline.write_errors(),
               pipeline.ephemerides(), decoder->framer_stats().frames_ok, decoder->framer_stats().bad_checksum,
               lidar_data, lidar_position, lidar_other, imu_packets, imu_bad, g_stop != 0 ? " [signal]" : "");
  return 0;
}

SKYRAY_REGISTER_COMMAND("live", "live --config live.yaml [--duration-s S]", run_live);

}  // namespace skyray::cli
