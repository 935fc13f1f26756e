// Fixed-capacity store of Keplerian broadcast ephemerides for the ECU, kept in
// the order RTKLIB's uniqnav() leaves nav.eph in (transmission time, then toe,
// then satellite; rtklib src/rinex.c cmpeph), so core's select_kepler() finds
// the same record as on the host, where the RINEX reader sorts a std::vector.
//
// Insert rules (no heap, O(Capacity) shifting, which is cheap next to an SPP epoch):
//  * same (sat, iode, toe) already present: replaced (a re-broadcast of one upload);
//  * table full: the record with the oldest toe is evicted first (it is the one
//    select_kepler() is least likely to pick: MAXDTOE is 2 h around toe).
// Every outcome is counted, so a too-small capacity shows up in the statistics.
#pragma once
#include <cstddef>
#include <cstdint>

#include "core/common/span.hpp"
#include "core/common/status.hpp"
#include "core/gnss/ephemeris.hpp"

namespace skyray::hal {

struct EphemerisTableStats {
  std::uint32_t inserted = 0;  ///< new records
  std::uint32_t replaced = 0;  ///< duplicates of (sat, iode, toe) overwritten
  std::uint32_t evicted = 0;   ///< records dropped to make room (oldest toe)
};

template <int Capacity>
class EphemerisTable {
  static_assert(Capacity > 0, "an ephemeris table needs room for at least one record");

 public:
  static constexpr int kCapacity = Capacity;

  /// Always kOk: a full table makes room by eviction (counted), never refuses.
  Status insert(const KeplerEphemeris& eph) {
    for (int i = 0; i < n_; ++i) {
      if (eph_[i].sat == eph.sat && eph_[i].iode == eph.iode && eph_[i].toe.sec == eph.toe.sec) {
        remove_at(i);
        ++stats_.replaced;
        place(eph);
        return Status::kOk;
      }
    }
    if (n_ == Capacity) {
      remove_at(oldest_toe_index());
      ++stats_.evicted;
    }
    ++stats_.inserted;
    place(eph);
    return Status::kOk;
  }

  void clear() { n_ = 0; }
  int size() const { return n_; }
  const KeplerEphemeris& operator[](int i) const { return eph_[i]; }
  Span<const KeplerEphemeris> view() const { return Span<const KeplerEphemeris>(eph_, static_cast<std::size_t>(n_)); }
  const EphemerisTableStats& stats() const { return stats_; }

  /// RTKLIB cmpeph order; whole seconds as the host NavData::finalize() compares.
  static bool before(const KeplerEphemeris& a, const KeplerEphemeris& b) {
    if (a.ttr.sec != b.ttr.sec) return a.ttr.sec < b.ttr.sec;
    if (a.toe.sec != b.toe.sec) return a.toe.sec < b.toe.sec;
    return a.sat.index() < b.sat.index();
  }

 private:
  int oldest_toe_index() const {
    int k = 0;
    for (int i = 1; i < n_; ++i)
      if (eph_[i].toe.sec < eph_[k].toe.sec) k = i;
    return k;
  }
  void remove_at(int i) {
    for (int j = i; j + 1 < n_; ++j) eph_[j] = eph_[j + 1];
    --n_;
  }
  /// Insert after every record that does not sort after it (stable, as std::stable_sort).
  void place(const KeplerEphemeris& eph) {
    int pos = n_;
    while (pos > 0 && before(eph, eph_[pos - 1])) --pos;
    for (int j = n_; j > pos; --j) eph_[j] = eph_[j - 1];
    eph_[pos] = eph;
    ++n_;
  }

  KeplerEphemeris eph_[Capacity];
  int n_ = 0;
  EphemerisTableStats stats_;
};

}  // namespace skyray::hal
