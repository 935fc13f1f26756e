#include "ports/sim/velodyne_pcap_writer.hpp"

#include <cmath>
#include <cstring>

#include "core/time/gnss_time.hpp"

namespace skyray::sim {
namespace {

constexpr int kBlocks = 12;
constexpr std::size_t kPayload = 1206;
constexpr std::size_t kFrame = 14 + 20 + 8 + kPayload;  // 1248 bytes on the wire
constexpr double kGpsToUnix_s = 315964800.0;             // 1980-01-06 - 1970-01-01

void put16le(unsigned char* b, unsigned v) {
  b[0] = static_cast<unsigned char>(v & 0xFF);
  b[1] = static_cast<unsigned char>((v >> 8) & 0xFF);
}
void put16be(unsigned char* b, unsigned v) {
  b[0] = static_cast<unsigned char>((v >> 8) & 0xFF);
  b[1] = static_cast<unsigned char>(v & 0xFF);
}
void put32le(unsigned char* b, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) b[i] = static_cast<unsigned char>((v >> (8 * i)) & 0xFF);
}

}  // namespace

bool VelodynePcapWriter::open(const std::string& path, const LidarModel& model, double t0_gpst_s) {
  f_ = std::fopen(path.c_str(), "wb");
  if (f_ == nullptr) return false;
  model_ = model;
  t0_gpst_s_ = t0_gpst_s;
  columns_per_block_ = model.elevation_deg.size() == 16 ? 2 : 1;
  unsigned char h[24];
  put32le(h, 0xA1B2C3D4u);  // microsecond timestamps, little-endian file
  put16le(h + 4, 2);
  put16le(h + 6, 4);
  put32le(h + 8, 0);
  put32le(h + 12, 0);
  put32le(h + 16, 65535);
  put32le(h + 20, 1);  // LINKTYPE_ETHERNET
  return std::fwrite(h, 1, sizeof h, f_) == sizeof h;
}

bool VelodynePcapWriter::add_sweep(const LidarRawSweep& sweep) {
  const std::size_t n_laser = static_cast<std::size_t>(sweep.n_laser);
  const std::size_t per_packet = static_cast<std::size_t>(kBlocks * columns_per_block_);
  for (std::size_t c = 0; c < sweep.column_t_s.size(); ++c) {
    col_t_.push_back(sweep.column_t_s[c]);
    col_az_.push_back(sweep.column_azimuth_deg[c]);
    dist_.insert(dist_.end(), sweep.distance_2mm.begin() + static_cast<long>(c * n_laser),
                 sweep.distance_2mm.begin() + static_cast<long>((c + 1) * n_laser));
    inten_.insert(inten_.end(), sweep.intensity.begin() + static_cast<long>(c * n_laser),
                  sweep.intensity.begin() + static_cast<long>((c + 1) * n_laser));
    if (col_t_.size() == per_packet && !flush_packet()) return false;
  }
  return true;
}

bool VelodynePcapWriter::flush_packet() {
  const std::size_t n_laser = model_.elevation_deg.size();
  unsigned char pkt[kFrame];
  std::memset(pkt, 0, sizeof pkt);
  // Ethernet: broadcast from a Velodyne OUI (60:76:88) source.
  std::memset(pkt, 0xFF, 6);
  const unsigned char src[6] = {0x60, 0x76, 0x88, 0x00, 0x00, 0x01};
  std::memcpy(pkt + 6, src, 6);
  put16be(pkt + 12, 0x0800);
  unsigned char* ip = pkt + 14;
  ip[0] = 0x45;
  put16be(ip + 2, static_cast<unsigned>(20 + 8 + kPayload));
  put16be(ip + 4, ip_id_++);
  put16be(ip + 6, 0x4000);  // don't fragment
  ip[8] = 255;
  ip[9] = 17;  // UDP
  const unsigned char sip[4] = {192, 168, 1, 201}, dip[4] = {255, 255, 255, 255};
  std::memcpy(ip + 12, sip, 4);
  std::memcpy(ip + 16, dip, 4);
  std::uint32_t sum = 0;
  for (int i = 0; i < 20; i += 2) sum += static_cast<std::uint32_t>((ip[i] << 8) | ip[i + 1]);
  while (sum >> 16) sum = (sum & 0xFFFF) + (sum >> 16);
  put16be(ip + 10, static_cast<unsigned>(~sum & 0xFFFF));
  unsigned char* udp = ip + 20;
  put16be(udp, 2368);
  put16be(udp + 2, 2368);
  put16be(udp + 4, static_cast<unsigned>(8 + kPayload));  // checksum 0: none (IPv4)
  unsigned char* pl = udp + 8;
  for (int b = 0; b < kBlocks; ++b) {
    unsigned char* blk = pl + 100 * b;
    blk[0] = 0xFF;
    blk[1] = 0xEE;
    const std::size_t c0 = static_cast<std::size_t>(b * columns_per_block_);
    const long az = std::lround(col_az_[c0] * 100.0) % 36000;
    put16le(blk + 2, static_cast<unsigned>(az));
    for (int j = 0; j < 32; ++j) {
      const std::size_t col = c0 + static_cast<std::size_t>(j) / n_laser;
      const std::size_t laser = static_cast<std::size_t>(j) % n_laser;
      put16le(blk + 4 + 3 * j, dist_[col * n_laser + laser]);
      blk[4 + 3 * j + 2] = inten_[col * n_laser + laser];
    }
  }
  // Packet time = first firing; UTC = GPST - leap seconds.
  const double gpst = t0_gpst_s_ + col_t_.front();
  const GnssTime g = GnssTime::from_seconds(gpst);
  const double utc = gpst - leap_seconds_at_gpst(g);
  const double us_in_hour = std::fmod(utc, 3600.0) * 1e6;
  put32le(pl + 1200, static_cast<std::uint32_t>(std::llround(std::floor(us_in_hour))));
  pl[1204] = 0x37;
  pl[1205] = n_laser == 16 ? 0x22 : 0x21;
  // Record header: host capture time, a 100 us network delay after the packet.
  const double unix_s = utc + kGpsToUnix_s + (col_t_.back() - col_t_.front()) + 1e-4;
  const double sec = std::floor(unix_s);
  unsigned char rec[16];
  put32le(rec, static_cast<std::uint32_t>(sec));
  put32le(rec + 4, static_cast<std::uint32_t>(std::llround(std::floor((unix_s - sec) * 1e6))));
  put32le(rec + 8, static_cast<std::uint32_t>(kFrame));
  put32le(rec + 12, static_cast<std::uint32_t>(kFrame));
  col_t_.clear();
  col_az_.clear();
  dist_.clear();
  inten_.clear();
  ++packets_;
  return std::fwrite(rec, 1, sizeof rec, f_) == sizeof rec && std::fwrite(pkt, 1, sizeof pkt, f_) == sizeof pkt;
}

bool VelodynePcapWriter::close() {
  if (f_ == nullptr) return true;
  const bool ok = std::fclose(f_) == 0;
  f_ = nullptr;
  return ok;
}

}  // namespace skyray::sim
