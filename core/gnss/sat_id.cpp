#include "core/gnss/sat_id.hpp"

namespace skyray {
namespace {

struct Range {
  GnssSystem sys;
  int first_prn;
  int count;
};
constexpr Range kRanges[] = {
    {GnssSystem::kGps, 1, kMaxSatGps},     {GnssSystem::kGlonass, 1, kMaxSatGlo},
    {GnssSystem::kGalileo, 1, kMaxSatGal}, {GnssSystem::kBeidou, 1, kMaxSatBds},
    {GnssSystem::kQzss, 1, kMaxSatQzs},    {GnssSystem::kSbas, 120, kMaxSatSbs},
    {GnssSystem::kNavic, 1, kMaxSatIrn},
};

}  // namespace

bool SatId::valid() const { return index() >= 0; }

int SatId::index() const {
  int base = 0;
  for (const Range& r : kRanges) {
    if (r.sys == sys) {
      const int k = static_cast<int>(prn) - r.first_prn;
      return (k >= 0 && k < r.count) ? base + k : -1;
    }
    base += r.count;
  }
  return -1;
}

SatId sat_from_index(int index) {
  int base = 0;
  for (const Range& r : kRanges) {
    if (index >= base && index < base + r.count) {
      return SatId{r.sys, static_cast<std::uint8_t>(index - base + r.first_prn)};
    }
    base += r.count;
  }
  return SatId{};
}

bool parse_system_letters(const char* text, SystemMask* mask) {
  *mask = 0;
  for (const char* c = text; *c != '\0'; ++c) {
    if (*c == ',' || *c == ' ') continue;
    const GnssSystem sys = system_from_letter(*c);
    if (sys == GnssSystem::kNone) {
      *mask = 0;
      return false;
    }
    *mask = static_cast<SystemMask>(*mask | system_bit(sys));
  }
  return *mask != 0;
}

GnssSystem system_from_letter(char c) {
  switch (c) {
    case 'G': return GnssSystem::kGps;
    case 'R': return GnssSystem::kGlonass;
    case 'E': return GnssSystem::kGalileo;
    case 'C': return GnssSystem::kBeidou;
    case 'J': return GnssSystem::kQzss;
    case 'S': return GnssSystem::kSbas;
    case 'I': return GnssSystem::kNavic;
    default: return GnssSystem::kNone;
  }
}

char system_letter(GnssSystem s) {
  switch (s) {
    case GnssSystem::kGps: return 'G';
    case GnssSystem::kGlonass: return 'R';
    case GnssSystem::kGalileo: return 'E';
    case GnssSystem::kBeidou: return 'C';
    case GnssSystem::kQzss: return 'J';
    case GnssSystem::kSbas: return 'S';
    case GnssSystem::kNavic: return 'I';
    case GnssSystem::kNone: break;
  }
  return '?';
}

void SatId::to_rinex(char out[4]) const {
  int n = prn;
  if (sys == GnssSystem::kSbas) n -= 100;
  if (n < 0 || n > 99) n = 0;
  out[0] = system_letter(sys);
  out[1] = static_cast<char>('0' + n / 10);
  out[2] = static_cast<char>('0' + n % 10);
  out[3] = '\0';
}

bool parse_sat_id(const char* text, int len, SatId* out) {
  if (len < 2 || len > 3) return false;
  GnssSystem sys = GnssSystem::kGps;
  int i = 0;
  if (text[0] != ' ' && (text[0] < '0' || text[0] > '9')) {
    sys = system_from_letter(text[0]);
    if (sys == GnssSystem::kNone) return false;
    i = 1;
  } else if (text[0] == ' ') {
    i = 1;
  }
  int n = 0, digits = 0;
  for (; i < len; ++i) {
    if (text[i] == ' ' && digits == 0) continue;
    if (text[i] < '0' || text[i] > '9') return false;
    n = n * 10 + (text[i] - '0');
    ++digits;
  }
  if (digits == 0) return false;
  if (sys == GnssSystem::kSbas) n += 100;
  SatId s{sys, static_cast<std::uint8_t>(n)};
  if (!s.valid()) return false;
  *out = s;
  return true;
}

}  // namespace skyray
