// skyray decode ubx|velodyne|xsens|pcap <file> [--out file.csv]: a recorded
// byte stream to CSV, in the formats of cli.md "Decoder output". It drives the
// same hal/ decoders the live path uses, so a decode of a log shows exactly
// what `skyray live` would have seen.
//
// Bad input (exit 2, one line naming the file and the byte offset): a file
// with no frame of the protocol at all, a frame that fails its checksum, a
// frame whose payload the message decoder rejects, a broken capture structure,
// a raw Velodyne stream that is not a whole number of 1206-byte payloads.
// Bytes between frames (other protocols, line noise) are skipped and counted.
#include "ports/cli/command_registry.hpp"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "core/gnss/sat_id.hpp"
#include "core/time/gnss_time.hpp"
#include "hal/pcap/capture_reader.hpp"
#include "hal/ubx/ubx_decoder.hpp"
#include "hal/ubx/ubx_signal_map.hpp"
#include "hal/velodyne/data_packet_decoder.hpp"
#include "hal/velodyne/model_detector.hpp"
#include "hal/xsens/mtdata2.hpp"
#include "hal/xsens/xbus_framer.hpp"
#include "ports/common/fixed_fields.hpp"
#include "ports/posix/pcap_replay_port.hpp"

namespace skyray::cli {
namespace {

constexpr std::int64_t kSecondsPerWeek = 604800;

int usage(const char* msg) {
  if (msg != nullptr) std::fprintf(stderr, "skyray decode: %s\n", msg);
  std::fprintf(stderr,
               "usage: skyray decode ubx|velodyne|xsens|pcap <file> [--out file.csv]\n"
               "                     [--model HDL-32E|VLP-16] [--min-range-m R] [--max-range-m R]   (velodyne, pcap)\n");
  return 2;
}

int bad_input(const std::string& file, std::uint64_t offset, const std::string& what) {
  std::fprintf(stderr, "skyray decode: %s: byte offset %llu: %s\n", file.c_str(),
               static_cast<unsigned long long>(offset), what.c_str());
  return 2;
}

bool read_file(const std::string& path, std::vector<std::uint8_t>* out) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr) return false;
  std::uint8_t buf[65536];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) out->insert(out->end(), buf, buf + n);
  std::fclose(f);
  return true;
}

/// "dir/x.csv" + "ephemeris" -> "dir/x.ephemeris.csv" (cli.md: next to the main file).
std::string side_file(const std::string& out, const char* kind) {
  const std::size_t slash = out.find_last_of('/');
  const std::size_t dot = out.find_last_of('.');
  const std::string stem = (dot != std::string::npos && (slash == std::string::npos || dot > slash)) ? out.substr(0, dot) : out;
  return stem + "." + kind + ".csv";
}

// Output file that is created only when the first row arrives.
class LazyCsv {
 public:
  LazyCsv(std::string path, const char* header) : path_(std::move(path)), header_(header) {}
  ~LazyCsv() {
    if (f_ != nullptr && f_ != stdout) std::fclose(f_);
  }
  std::FILE* get() {
    if (f_ == nullptr && !failed_) {
      f_ = path_.empty() ? stdout : std::fopen(path_.c_str(), "w");
      if (f_ == nullptr) failed_ = true;
      else std::fprintf(f_, "%s\n", header_);
    }
    return f_;
  }
  bool failed() const { return failed_; }
  long rows = 0;

 private:
  std::string path_;
  const char* header_;
  std::FILE* f_ = nullptr;
  bool failed_ = false;
};

// ---------------------------------------------------------------- UBX
class UbxCsvSink final : public hal::UbxMessageSink {
 public:
  UbxCsvSink(LazyCsv* obs, LazyCsv* eph, LazyCsv* pvt, hal::UbxDecoder* decoder)
      : obs_(obs), eph_(eph), pvt_(pvt), decoder_(decoder) {}

  void on_rawx(const hal::RawxMessage& m) override {
    // The 10-bit LNAV week needs a reference: the receiver's own RAWX week.
    if (m.week != 0) decoder_->assembler().set_reference_week(m.week);
    std::FILE* f = obs_->get();
    if (f == nullptr) return;
    for (int i = 0; i < m.num_meas; ++i) {
      const hal::RawxMeas& r = m.meas[i];
      const SatId sat = hal::ubx_satellite(r.gnss_id, r.sv_id);
      const SignalCode code = hal::ubx_signal_code(r.gnss_id, r.sig_id, m.version);
      if (!sat.valid() || code.empty()) {
        ++skipped_;  // no RINEX name (IMES, GLONASS slot 255, signals RTKLIB has no code for)
        continue;
      }
      char name[4];
      sat.to_rinex(name);
      // t: GPST seconds since 1980-01-06 (dataset-format.md), rcvTow unrounded.
      const double t = static_cast<double>(m.week) * static_cast<double>(kSecondsPerWeek) + m.rcv_tow_s;
      std::fprintf(f, "%.6f,%s,%c%c,", t, name, code.band, code.attr);
      // Validity as RTKLIB decode_rxmrawx (docs/protocols.md 1.2): empty where the receiver says invalid.
      if ((r.trk_stat & hal::rawx_trk::kPrValid) != 0) std::fprintf(f, "%.3f", r.pr_m);
      std::fputc(',', f);
      if ((r.trk_stat & hal::rawx_trk::kCpValid) != 0 && r.cp_cyc != -0.5 && (r.cp_stdev & 0x0F) <= hal::kRawxCpStdevValidMax)
        std::fprintf(f, "%.3f", r.cp_cyc);
      std::fprintf(f, ",%.3f,%u,%u\n", static_cast<double>(r.dop_hz), r.cno_dbhz, r.locktime_ms);
      ++obs_->rows;
    }
  }

  void on_ephemeris(const KeplerEphemeris& e) override {
    std::FILE* f = eph_->get();
    if (f == nullptr) return;
    char name[4];
    e.sat.to_rinex(name);
    std::fprintf(f, "%s,%d,%.3f,%.3f,%.3f,%d,%d,%d,%d,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n",
                 name, e.week, e.toe.to_seconds(), e.toc.to_seconds(), e.ttr.to_seconds(), e.iode, e.iodc, e.sva, e.svh,
                 e.sqrt_a, e.e, e.i0_rad, e.omega0_rad, e.omega_rad, e.m0_rad, e.delta_n_radps, e.omega_dot_radps,
                 e.idot_radps, e.crc_m, e.crs_m, e.cuc_rad, e.cus_rad, e.cic_rad, e.cis_rad, e.af0_s, e.af1_sps,
                 e.af2_sps2, e.tgd_s[0]);
    ++eph_->rows;
  }

  void on_nav_pvt(const hal::NavPvt& p) override {
    std::FILE* f = pvt_->get();
    if (f == nullptr) return;
    GnssTime t;
    if (p.gpst(&t)) std::fprintf(f, "%.3f", t.to_seconds());
    std::fprintf(f, ",%u,%d,%d,%u,%.7f,%.7f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%.2f\n", p.itow_ms,
                 static_cast<int>(p.fix_type), p.gnss_fix_ok() ? 1 : 0, p.num_sv, p.lat_deg, p.lon_deg, p.height_m,
                 p.height_msl_m, p.h_acc_m, p.v_acc_m, p.vel_n_mps, p.vel_e_mps, p.vel_d_mps, p.pdop);
    ++pvt_->rows;
  }

  long skipped() const { return skipped_; }

 private:
  LazyCsv* obs_;
  LazyCsv* eph_;
  LazyCsv* pvt_;
  hal::UbxDecoder* decoder_;
  long skipped_ = 0;
};

int decode_ubx(const std::string& file, const std::vector<std::uint8_t>& bytes, const std::string& out) {
  LazyCsv obs(out, "t,sat,sig,pr_m,cp_cyc,do_hz,cn0_dbhz,lock_ms");
  LazyCsv eph(out.empty() ? "/dev/null" : side_file(out, "ephemeris"),
              "sat,week,toe_s,toc_s,ttr_s,iode,iodc,sva,svh,sqrt_a,e,i0_rad,omega0_rad,omega_rad,m0_rad,delta_n_radps,"
              "omega_dot_radps,idot_radps,crc_m,crs_m,cuc_rad,cus_rad,cic_rad,cis_rad,af0_s,af1_sps,af2_sps2,tgd_s");
  LazyCsv pvt(out.empty() ? "/dev/null" : side_file(out, "pvt"),
              "t,itow_ms,fix_type,gnss_fix_ok,num_sv,lat_deg,lon_deg,height_m,height_msl_m,h_acc_m,v_acc_m,"
              "vel_n_mps,vel_e_mps,vel_d_mps,pdop");
  if (obs.get() == nullptr) {  // the main file always exists, even without RAWX
    std::fprintf(stderr, "skyray decode: %s: cannot write\n", out.c_str());
    return 2;
  }
  auto decoder = std::make_unique<hal::UbxDecoder>();
  UbxCsvSink sink(&obs, &eph, &pvt, decoder.get());
  decoder->set_sink(&sink);
  // One byte at a time, so a rejected frame is pinned to the byte that
  // completed it (the framer runs at >100 MB/s in 1-byte feeds).
  for (std::size_t i = 0; i < bytes.size(); ++i) {
    const std::uint32_t bad_ck = decoder->framer_stats().bad_checksum;
    const std::uint32_t bad_msg = decoder->stats().decode_errors;
    decoder->feed(&bytes[i], 1);
    if (decoder->framer_stats().bad_checksum != bad_ck)
      return bad_input(file, i, "UBX checksum failure (frame ending here)");
    if (decoder->stats().decode_errors != bad_msg)
      return bad_input(file, i, std::string("malformed UBX message (frame ending here): ") +
                                    to_string(decoder->stats().last_error));
  }
  decoder->flush();
  if (decoder->framer_stats().frames_ok == 0) return bad_input(file, 0, "no UBX frame found");
  if (obs.failed() || eph.failed() || pvt.failed()) {
    std::fprintf(stderr, "skyray decode: %s: cannot write\n", out.c_str());
    return 2;
  }
  std::fprintf(stderr, "skyray decode: %s: %u frames (%u RAWX, %u SFRBX, %u NAV-PVT, %u other), %ld rows, %ld measurements without a RINEX name, %llu bytes skipped, %ld ephemerides, %ld PVT rows\n",
               file.c_str(), decoder->framer_stats().frames_ok, decoder->stats().rawx, decoder->stats().sfrbx,
               decoder->stats().nav_pvt, decoder->stats().other, obs.rows, sink.skipped(),
               static_cast<unsigned long long>(decoder->framer_stats().bytes_skipped), eph.rows, pvt.rows);
  return 0;
}

// ---------------------------------------------------------------- Xsens
void print_values(std::FILE* f, bool present, const double* v, int n) {
  for (int i = 0; i < n; ++i) {
    std::fputc(',', f);
    if (present) std::fprintf(f, "%.9g", v[i]);
  }
}

int decode_xsens(const std::string& file, const std::vector<std::uint8_t>& bytes, const std::string& out) {
  LazyCsv csv(out, "t,packet_counter,qw,qx,qy,qz,acc_x,acc_y,acc_z,gyr_x,gyr_y,gyr_z");
  auto framer = std::make_unique<hal::XbusFramer<hal::kXbusMaxDataBytes>>();
  long frames = 0, other = 0;
  std::size_t pos = 0;
  while (pos < bytes.size()) {
    hal::XbusFrame fr;
    bool ready = false;
    const std::uint32_t bad_ck = framer->counters().bad_checksum;
    // One byte at a time, so a rejected frame is pinned to the byte that completed it.
    const std::size_t used = framer->consume(&bytes[pos], 1, fr, ready);
    if (framer->counters().bad_checksum != bad_ck) return bad_input(file, pos, "Xbus checksum failure (frame ending here)");
    if (used == 0) break;
    pos += used;
    if (!ready) continue;
    ++frames;
    if (fr.message_id != hal::kXbusMidMtData2) {
      ++other;
      continue;
    }
    hal::MtData2 m;
    const Status s = hal::decode_mtdata2(fr.data, fr.size, m);
    if (s != Status::kOk) return bad_input(file, pos - 1, std::string("malformed MTData2 frame ending here: ") + to_string(s));
    std::FILE* f = csv.get();
    if (f == nullptr) break;
    // t: the device's own sample time in seconds (SampleTimeFine is 10 kHz ticks,
    // xsens-official XsDataPacket_sampleTime64); empty without a sample time.
    if ((m.present & (hal::kXsSampleTimeFine | hal::kXsSampleTimeCoarse)) != 0)
      std::fprintf(f, "%.4f", static_cast<double>(hal::xsens_sample_time_ticks(m)) * 1e-4);
    std::fputc(',', f);
    if ((m.present & hal::kXsPacketCounter) != 0) std::fprintf(f, "%u", m.packet_counter);
    print_values(f, (m.present & hal::kXsQuaternion) != 0, m.quaternion, 4);
    print_values(f, (m.present & hal::kXsAcceleration) != 0, m.acceleration_mps2, 3);
    print_values(f, (m.present & hal::kXsRateOfTurn) != 0, m.rate_of_turn_radps, 3);
    std::fputc('\n', f);
    ++csv.rows;
  }
  if (frames == 0) return bad_input(file, 0, "no Xbus frame found");
  if (csv.failed()) {
    std::fprintf(stderr, "skyray decode: %s: cannot write\n", out.c_str());
    return 2;
  }
  std::fprintf(stderr, "skyray decode: %s: %ld frames, %ld MTData2 rows, %ld other messages, %u garbage bytes\n",
               file.c_str(), frames, csv.rows, other, framer->counters().garbage_bytes);
  return 0;
}

// ---------------------------------------------------------------- Velodyne
struct VelodyneOptions {
  hal::VelodyneModel model = hal::VelodyneModel::kUnknown;  ///< unknown = detect from timing
  hal::VelodyneDecoderConfig decoder;
};

struct DataPayload {
  std::vector<std::uint8_t> bytes;
  std::int64_t capture_ns = 0;  ///< 0 for a raw stream
  std::uint64_t offset = 0;     ///< where it ends in the input file (for error lines)
};

bool is_capture_file(const std::vector<std::uint8_t>& b) {
  if (b.size() < 4) return false;
  const std::uint32_t le = static_cast<std::uint32_t>(b[0]) | (static_cast<std::uint32_t>(b[1]) << 8) |
                           (static_cast<std::uint32_t>(b[2]) << 16) | (static_cast<std::uint32_t>(b[3]) << 24);
  return le == 0xA1B2C3D4u || le == 0xD4C3B2A1u || le == 0xA1B23C4Du || le == 0x4D3CB2A1u || le == 0x0A0D0D0Au;
}

/// Packet time: the sensor's "us since the top of the hour" placed in the
/// hour of the capture clock, snapped to within +-30 min of it (vdecoder
/// resolveHourAmbiguity, docs/protocols.md 2.1). Without a capture time the
/// result is seconds since the top of the hour.
double packet_time_s(std::uint32_t us_of_hour, std::int64_t capture_ns) {
  const double in_hour_s = static_cast<double>(us_of_hour) * 1e-6;
  if (capture_ns == 0) return in_hour_s;
  const double cap_s = static_cast<double>(capture_ns) * 1e-9;
  double t = std::floor(cap_s / 3600.0) * 3600.0 + in_hour_s;
  if (t - cap_s > 1800.0) t -= 3600.0;
  if (cap_s - t > 1800.0) t += 3600.0;
  return t;
}

int decode_velodyne(const std::string& file, const std::vector<std::uint8_t>& bytes, bool require_capture,
                    const VelodyneOptions& opt, const std::string& out) {
  std::vector<DataPayload> packets;
  if (is_capture_file(bytes)) {
    ports::PcapReplayPort port(ports::PcapReplayConfig{file, hal::kVelodyneDataPort, ports::PcapReplayConfig::Pacing::kFast});
    if (!port.open()) return bad_input(file, 0, port.error());
    std::vector<std::uint8_t> buf(65536);
    while (true) {
      const ports::ReadChunk c = port.read(buf.data(), buf.size(), 0);
      if (c.status == ports::PortStatus::kEnd) break;
      if (c.status == ports::PortStatus::kError) return bad_input(file, port.offset(), "malformed capture structure");
      if (c.status != ports::PortStatus::kOk || c.size != hal::kVelodyneDataPacketBytes) continue;
      packets.push_back({std::vector<std::uint8_t>(buf.begin(), buf.begin() + static_cast<long>(c.size)), c.source_time_ns, port.offset()});
    }
  } else if (require_capture) {
    return bad_input(file, 0, "not a pcap/pcapng capture (no known magic)");
  } else {
    // A raw stream of 1206-byte data payloads back to back.
    if (bytes.empty() || bytes.size() % hal::kVelodyneDataPacketBytes != 0)
      return bad_input(file, bytes.size() - bytes.size() % hal::kVelodyneDataPacketBytes,
                       "not a pcap and not a whole number of 1206-byte Velodyne data payloads");
    for (std::size_t p = 0; p < bytes.size(); p += hal::kVelodyneDataPacketBytes)
      packets.push_back({std::vector<std::uint8_t>(bytes.begin() + static_cast<long>(p),
                                                   bytes.begin() + static_cast<long>(p + hal::kVelodyneDataPacketBytes)),
                         0, p});
  }
  if (packets.empty()) return bad_input(file, 0, "no 1206-byte Velodyne data packet to UDP port 2368");

  hal::VelodyneModelDetector detector(opt.model);
  for (const auto& p : packets) {
    if (detector.model() != hal::VelodyneModel::kUnknown) break;
    detector.feed(p.bytes.data(), p.bytes.size());
  }
  if (detector.model() == hal::VelodyneModel::kUnknown)
    return bad_input(file, 0, "cannot tell VLP-16 from HDL-32E from the packet timing; give --model");
  const hal::LaserCalibration cal = detector.model() == hal::VelodyneModel::kVlp16 ? hal::default_vlp16_calibration()
                                                                                   : hal::default_hdl32e_calibration();
  hal::LaserTable table;
  hal::VelodyneDataDecoder decoder;
  if (hal::build_laser_table(detector.model(), cal, table) != Status::kOk || decoder.init(table, opt.decoder) != Status::kOk) {
    std::fprintf(stderr, "skyray decode: internal error: laser table\n");
    return 1;
  }
  LazyCsv csv(out, "frame,t,x,y,z,intensity,ring,azimuth_deg");
  std::FILE* f = csv.get();
  if (f == nullptr) {
    std::fprintf(stderr, "skyray decode: %s: cannot write\n", out.c_str());
    return 2;
  }
  auto pkt = std::make_unique<hal::VelodyneDataPacket>();
  // Frames (revolutions) are cut where the azimuth wraps past 0, the rule of
  // hal/velodyne/revolution_assembler.hpp: a drop of more than half a turn.
  constexpr float kHalfTurn = 3.14159265f;
  long frame = 0;
  bool have_last = false;
  float last_az = 0.0f;
  for (const auto& p : packets) {
    const Status s = decoder.decode(p.bytes.data(), p.bytes.size(), *pkt);
    if (s != Status::kOk) return bad_input(file, p.offset, std::string("bad Velodyne data packet: ") + to_string(s));
    const double t0 = packet_time_s(pkt->timestamp_us_of_hour, p.capture_ns);
    for (std::size_t i = 0; i < pkt->num_points; ++i) {
      const hal::VelodynePoint& q = pkt->points[i];
      if (have_last && q.azimuth_rad + kHalfTurn < last_az) ++frame;
      have_last = true;
      last_az = q.azimuth_rad;
      // Round to the printed 0.001 deg first, so 359.9996 prints as 0.000, not 360.000.
      double az_deg = std::round(static_cast<double>(q.azimuth_rad) * 57.29577951308232 * 1000.0) / 1000.0;
      if (az_deg >= 360.0) az_deg -= 360.0;
      std::fprintf(f, "%ld,%.6f,%.4f,%.4f,%.4f,%u,%u,%.3f\n", frame, t0 + static_cast<double>(q.time_s),
                   static_cast<double>(q.x_m), static_cast<double>(q.y_m), static_cast<double>(q.z_m), q.intensity,
                   q.ring, az_deg);
      ++csv.rows;
    }
  }
  std::fprintf(stderr, "skyray decode: %s: %zu data packets, model %s, %ld points, %ld frame(s)\n", file.c_str(),
               packets.size(), detector.model() == hal::VelodyneModel::kVlp16 ? "VLP-16" : "HDL-32E", csv.rows,
               frame + 1);
  return 0;
}

}  // namespace

int run_decode(int argc, char** argv) {
  if (argc < 4) return usage("needs a kind and a file");
  const std::string kind = argv[2];
  const std::string file = argv[3];
  std::string out;
  VelodyneOptions vopt;
  for (int i = 4; i < argc; ++i) {
    const std::string a = argv[i];
    const bool has_value = i + 1 < argc;
    if (a == "--out" && has_value) {
      out = argv[++i];
    } else if (a == "--model" && has_value) {
      const std::string m = argv[++i];
      if (m == "VLP-16") vopt.model = hal::VelodyneModel::kVlp16;
      else if (m == "HDL-32E") vopt.model = hal::VelodyneModel::kHdl32e;
      else return usage("--model is HDL-32E or VLP-16");
    } else if ((a == "--min-range-m" || a == "--max-range-m") && has_value) {
      double r = 0.0;
      if (!ports::parse_real(argv[++i], &r) || !(r >= 0.0) || r > 1000.0) return usage("ranges are metres in [0, 1000]");
      (a == "--min-range-m" ? vopt.decoder.min_range_m : vopt.decoder.max_range_m) = static_cast<float>(r);
    } else {
      return usage(("unknown or incomplete option " + a).c_str());
    }
  }
  std::vector<std::uint8_t> bytes;
  if (!read_file(file, &bytes)) {
    std::fprintf(stderr, "skyray decode: %s: cannot open\n", file.c_str());
    return 2;
  }
  if (kind == "ubx") return decode_ubx(file, bytes, out);
  if (kind == "xsens") return decode_xsens(file, bytes, out);
  if (kind == "velodyne") return decode_velodyne(file, bytes, false, vopt, out);
  if (kind == "pcap") return decode_velodyne(file, bytes, true, vopt, out);
  return usage("kind is ubx, velodyne, xsens or pcap");
}

SKYRAY_REGISTER_COMMAND("decode", "decode ubx|velodyne|xsens|pcap <file> [--out file.csv] [--model HDL-32E|VLP-16]", run_decode);

}  // namespace skyray::cli
