#include "ports/streams/ubx_log_reader.hpp"

#include <cstdio>

#include "hal/ubx/ubx_decoder.hpp"

namespace skyray::ports {

bool read_binary_file(const std::string& path, std::vector<std::uint8_t>* out) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr) return false;
  out->clear();
  std::uint8_t buf[65536];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) out->insert(out->end(), buf, buf + n);
  const bool ok = std::ferror(f) == 0;
  std::fclose(f);
  return ok;
}

namespace {

/// Pass 0: the first RAWX week of the log (0 if none).
struct WeekSink final : hal::UbxMessageSink {
  void on_rawx(const hal::RawxMessage& m) override {
    if (week == 0 && m.week != 0) week = m.week;
  }
  int week = 0;
};

/// Pass 1: navigation data.
struct NavSink final : hal::UbxMessageSink {
  NavSink(NavData* n, hal::UbxDecoder* d) : nav(n), decoder(d) {}
  void on_rawx(const hal::RawxMessage& m) override {
    if (m.week != 0) decoder->assembler().set_reference_week(m.week);
    if ((m.rec_stat & hal::rawx_rec::kLeapSec) != 0 && m.leap_s > 0) nav->leap_seconds = m.leap_s;
    ++rawx;
  }
  void on_ephemeris(const KeplerEphemeris& e) override {
    nav->eph.push_back(e);
    ++ephemerides;
  }
  void on_klobuchar(const KlobucharParams& ion) override { nav->ion_gps = ion; }
  void on_klobuchar_bds(const KlobucharParams& ion) override { nav->ion_bds = ion; }
  NavData* nav;
  hal::UbxDecoder* decoder;
  std::uint32_t rawx = 0, ephemerides = 0;
};

std::string offset_text(std::size_t offset) { return "byte offset " + std::to_string(offset); }

}  // namespace

/// Pass 2: epochs, delivered one per next().
struct UbxLogReader::EpochSink final : hal::UbxMessageSink {
  explicit EpochSink(hal::UbxDecoder* d) : decoder(d) {}
  void on_rawx(const hal::RawxMessage& m) override {
    if (m.week != 0) decoder->assembler().set_reference_week(m.week);
  }
  void on_obs_epoch(const ObsEpoch& e) override {
    // A RAWX without measurements (a receiver sends them before it tracks
    // anything) is no epoch, as the RINEX reader skips epochs without data.
    if (e.n == 0) return;
    if (target != nullptr) *target = e;
    got = true;
  }
  hal::UbxDecoder* decoder;
  ObsEpoch* target = nullptr;
  bool got = false;
};

UbxLogReader::UbxLogReader() = default;
UbxLogReader::~UbxLogReader() = default;

bool UbxLogReader::open(const std::string& path, NavData* nav, ParseError* err) {
  path_ = path;
  stats_ = UbxLogStats{};
  warnings_.clear();
  if (!read_binary_file(path, &bytes_)) return fail(err, path, 0, "", "cannot read file");
  // Pass 0 and 1 over the whole log; the decoders are large (tens of kB), so on the heap.
  auto first = std::make_unique<hal::UbxDecoder>();
  WeekSink week;
  first->set_sink(&week);
  first->feed(bytes_.data(), bytes_.size());
  first->flush();

  auto navdec = std::make_unique<hal::UbxDecoder>();
  navdec->assembler().set_reference_week(week.week);
  NavSink ns(nav, navdec.get());
  navdec->set_sink(&ns);
  // One byte at a time, so the first damaged frame is pinned to its last byte.
  std::size_t first_bad_ck = 0, first_bad_msg = 0;
  Status bad_msg_status = Status::kOk;
  for (std::size_t i = 0; i < bytes_.size(); ++i) {
    const std::uint32_t ck = navdec->framer_stats().bad_checksum;
    const std::uint32_t msg = navdec->stats().decode_errors;
    navdec->feed(&bytes_[i], 1);
    if (navdec->framer_stats().bad_checksum != ck && stats_.bad_checksum++ == 0) first_bad_ck = i;
    if (navdec->stats().decode_errors != msg && stats_.bad_message++ == 0) {
      first_bad_msg = i;
      bad_msg_status = navdec->stats().last_error;
    }
  }
  // A frame still open at the end of the file is a cut-off tail (the framer
  // holds its bytes; flush drops them).
  const std::uint32_t frames_before = navdec->framer_stats().frames_ok;
  const std::uint64_t skipped_before = navdec->framer_stats().bytes_skipped;
  navdec->flush();
  stats_.truncated_tail = navdec->framer_stats().bytes_skipped != skipped_before ||
                          navdec->framer_stats().frames_ok != frames_before;
  stats_.frames = navdec->framer_stats().frames_ok;
  stats_.rawx = ns.rawx;
  stats_.sfrbx = navdec->stats().sfrbx;
  stats_.ephemerides = ns.ephemerides;
  stats_.bytes_skipped = navdec->framer_stats().bytes_skipped;
  if (stats_.frames == 0) return fail(err, path, 0, "", "no UBX frame found (byte offset 0)");
  if (stats_.rawx == 0) return fail(err, path, 0, "", "no RXM-RAWX epoch in the log");
  if (stats_.bad_checksum > 0)
    warnings_.push_back(path + ": " + offset_text(first_bad_ck) + ": " + std::to_string(stats_.bad_checksum) +
                        " UBX frame(s) failed the checksum and were dropped (first ends here)");
  if (stats_.bad_message > 0)
    warnings_.push_back(path + ": " + offset_text(first_bad_msg) + ": " + std::to_string(stats_.bad_message) +
                        " malformed UBX message(s) dropped (first ends here): " + to_string(bad_msg_status));
  if (stats_.truncated_tail)
    warnings_.push_back(path + ": the log ends inside a UBX frame (cut off); the partial frame is dropped");
  if (stats_.ephemerides == 0)
    warnings_.push_back(path + ": no broadcast ephemeris in the log (RXM-SFRBX): no satellite can be used");

  decoder_ = std::make_unique<hal::UbxDecoder>();
  decoder_->assembler().set_reference_week(week.week);
  sink_ = std::make_unique<EpochSink>(decoder_.get());
  decoder_->set_sink(sink_.get());
  pos_ = 0;
  return true;
}

bool UbxLogReader::next(ObsEpoch* epoch) {
  if (decoder_ == nullptr) return false;
  sink_->target = epoch;
  sink_->got = false;
  while (pos_ < bytes_.size() && !sink_->got) decoder_->feed(&bytes_[pos_++], 1);
  if (!sink_->got) decoder_->flush();
  sink_->target = nullptr;
  return sink_->got;
}

}  // namespace skyray::ports
