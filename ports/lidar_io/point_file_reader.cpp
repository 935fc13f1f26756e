#include "ports/lidar_io/point_file_reader.hpp"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <sstream>

#include "ports/common/fixed_fields.hpp"

namespace skyray::ports {
namespace {

bool slurp(const std::string& path, std::string* bytes, ParseError* err) {
  std::ifstream f(path, std::ios::binary);  // not ios::ate: opening a pipe with it fails
  if (!f) return fail(err, path, 0, "", "cannot open");
  // A regular file: one read into a buffer of its size. Through a stringstream
  // (still the way for a pipe, whose size is unknown: the seek fails) the bytes
  // were copied three times, 9 % of a `skyray run` replay's instructions.
  f.seekg(0, std::ios::end);
  const std::streamoff size = f ? static_cast<std::streamoff>(f.tellg()) : std::streamoff{-1};
  // Far above any sensor's frame (an HDL-32E sweep is ~1.5 MB): refused, not allocated.
  constexpr std::streamoff kMaxBytes = std::streamoff{1} << 30;
  if (size > kMaxBytes) return fail(err, path, 0, "", "larger than 1 GiB: not a LiDAR frame");
  if (size >= 0) {
    bytes->resize(static_cast<std::size_t>(size));
    f.seekg(0, std::ios::beg);
    if (size > 0 && !f.read(&(*bytes)[0], size)) return fail(err, path, 0, "", "read failed (file changed while read?)");
    return true;
  }
  f.clear();
  std::ostringstream ss;
  ss << f.rdbuf();
  *bytes = ss.str();
  return true;
}

float load_f32_le(const char* p) {
  float v = 0.0f;
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__
  std::memcpy(&v, p, sizeof v);  // the host's own order: one load
#else
  std::uint32_t u = 0;
  for (int k = 3; k >= 0; --k) u = (u << 8) | static_cast<std::uint8_t>(p[k]);
  std::memcpy(&v, &u, sizeof v);
#endif
  return v;
}

std::vector<std::string> words(const std::string& line) {
  std::vector<std::string> w;
  std::istringstream is(line);
  std::string s;
  while (is >> s) w.push_back(s);
  return w;
}

}  // namespace

bool parse_pcd(const std::string& bytes, const std::string& name, std::vector<LidarPoint>* out, ParseError* err,
               std::vector<float>* times) {
  out->clear();
  if (times != nullptr) times->clear();
  std::vector<std::string> fields;
  std::vector<long> sizes, counts;
  std::vector<char> types;
  long points = -1;
  std::string data;
  std::size_t pos = 0;
  long line_no = 0;
  // Header: one keyword per line up to DATA (PCD v0.7 spec, section "file format").
  while (pos < bytes.size() && data.empty()) {
    std::size_t eol = bytes.find('\n', pos);
    if (eol == std::string::npos) eol = bytes.size();
    std::string line = bytes.substr(pos, eol - pos);
    pos = eol + 1;
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    const std::vector<std::string> w = words(line);
    if (w.empty()) continue;
    const std::string& key = w[0];
    auto numbers = [&](std::vector<long>* v) {
      for (std::size_t k = 1; k < w.size(); ++k) {
        long x = 0;
        if (!parse_int(w[k], &x) || x <= 0) return fail(err, name, line_no, key, "not a positive integer: " + w[k]);
        v->push_back(x);
      }
      return true;
    };
    if (key == "FIELDS") fields.assign(w.begin() + 1, w.end());
    else if (key == "SIZE") { if (!numbers(&sizes)) return false; }
    else if (key == "COUNT") { if (!numbers(&counts)) return false; }
    else if (key == "TYPE") {
      for (std::size_t k = 1; k < w.size(); ++k) types.push_back(w[k].empty() ? '?' : w[k][0]);
    } else if (key == "POINTS") {
      if (w.size() != 2 || !parse_int(w[1], &points) || points < 0)
        return fail(err, name, line_no, "POINTS", "not a count");
    } else if (key == "DATA") {
      if (w.size() != 2) return fail(err, name, line_no, "DATA", "missing kind");
      data = w[1];
    }
  }
  if (data.empty()) return fail(err, name, line_no, "DATA", "no DATA line in the header");
  if (counts.empty()) counts.assign(fields.size(), 1);
  if (fields.empty() || sizes.size() != fields.size() || types.size() != fields.size() ||
      counts.size() != fields.size())
    return fail(err, name, line_no, "FIELDS", "FIELDS, SIZE, TYPE and COUNT disagree in length");
  if (points < 0) return fail(err, name, line_no, "POINTS", "missing");
  int ix[3] = {-1, -1, -1};
  long offset[3] = {0, 0, 0};
  long column[3] = {0, 0, 0};
  long stride = 0, ncol = 0;
  long time_offset = -1, time_column = -1;  // optional per-point `time` (F4, s after the sweep start)
  for (std::size_t k = 0; k < fields.size(); ++k) {
    if (fields[k] == "time" && types[k] == 'F' && sizes[k] == 4) {
      time_offset = stride;
      time_column = ncol;
    }
    // PCD v0.7: SIZE is 1, 2, 4 or 8 bytes; a sane COUNT keeps the stride bounded.
    if (sizes[k] != 1 && sizes[k] != 2 && sizes[k] != 4 && sizes[k] != 8)
      return fail(err, name, line_no, "SIZE", "must be 1, 2, 4 or 8");
    if (counts[k] > 4096) return fail(err, name, line_no, "COUNT", "larger than 4096");
    for (int a = 0; a < 3; ++a) {
      if (fields[k] == std::string(1, static_cast<char>('x' + a))) {
        if (types[k] != 'F' || sizes[k] != 4) return fail(err, name, line_no, fields[k], "x y z must be F 4");
        ix[a] = static_cast<int>(k);
        offset[a] = stride;
        column[a] = ncol;
      }
    }
    stride += sizes[k] * counts[k];
    ncol += counts[k];
  }
  for (int a = 0; a < 3; ++a)
    if (ix[a] < 0) return fail(err, name, line_no, "FIELDS", "needs x y z");
  // Never trust POINTS for memory: at most one point per remaining byte.
  const std::size_t left = bytes.size() > pos ? bytes.size() - pos : 0;
  out->reserve(std::min(static_cast<std::size_t>(points), left));
  if (times != nullptr && time_offset >= 0) times->reserve(out->capacity());
  if (data == "binary") {
    // Overflow-safe form of points * stride <= left.
    if (stride <= 0 || static_cast<std::size_t>(points) > left / static_cast<std::size_t>(stride))
      return fail(err, name, 0, "DATA", "binary payload shorter than POINTS x point size (byte " +
                                            std::to_string(bytes.size()) + ")");
    for (long i = 0; i < points; ++i) {
      const char* p = bytes.data() + pos + static_cast<std::size_t>(i * stride);
      LidarPoint q;
      q.x_m = load_f32_le(p + offset[0]);
      q.y_m = load_f32_le(p + offset[1]);
      q.z_m = load_f32_le(p + offset[2]);
      out->push_back(q);
      if (times != nullptr && time_offset >= 0) times->push_back(load_f32_le(p + time_offset));
    }
    return true;
  }
  if (data == "ascii") {
    long read = 0;
    while (pos < bytes.size() && read < points) {
      std::size_t eol = bytes.find('\n', pos);
      if (eol == std::string::npos) eol = bytes.size();
      const std::vector<std::string> w = words(bytes.substr(pos, eol - pos));
      pos = eol + 1;
      ++line_no;
      if (w.empty()) continue;
      if (static_cast<long>(w.size()) < ncol) return fail(err, name, line_no, "DATA", "too few values");
      double v[3];
      for (int a = 0; a < 3; ++a)
        if (!parse_real(w[static_cast<std::size_t>(column[a])], &v[a]))
          return fail(err, name, line_no, fields[static_cast<std::size_t>(ix[a])], "not a number");
      LidarPoint q;
      q.x_m = static_cast<float>(v[0]);
      q.y_m = static_cast<float>(v[1]);
      q.z_m = static_cast<float>(v[2]);
      out->push_back(q);
      double tv = 0.0;
      if (times != nullptr && time_column >= 0) {
        if (!parse_real(w[static_cast<std::size_t>(time_column)], &tv))
          return fail(err, name, line_no, "time", "not a number");
        times->push_back(static_cast<float>(tv));
      }
      ++read;
    }
    if (read != points) return fail(err, name, line_no, "POINTS", "fewer ascii rows than POINTS");
    return true;
  }
  return fail(err, name, line_no, "DATA", "unsupported kind '" + data + "' (ascii or binary)");
}

bool read_pcd(const std::string& path, std::vector<LidarPoint>* out, ParseError* err, std::vector<float>* times) {
  std::string bytes;
  if (!slurp(path, &bytes, err)) return false;
  return parse_pcd(bytes, path, out, err, times);
}

bool read_kitti_bin(const std::string& path, std::vector<LidarPoint>* out, ParseError* err) {
  std::string bytes;
  if (!slurp(path, &bytes, err)) return false;
  out->clear();
  if (bytes.size() % 16 != 0)
    return fail(err, path, 0, "", "size " + std::to_string(bytes.size()) + " is not a multiple of 16 bytes");
  out->reserve(bytes.size() / 16);
  for (std::size_t i = 0; i + 16 <= bytes.size(); i += 16) {
    LidarPoint q;
    q.x_m = load_f32_le(bytes.data() + i);
    q.y_m = load_f32_le(bytes.data() + i + 4);
    q.z_m = load_f32_le(bytes.data() + i + 8);
    out->push_back(q);
  }
  return true;
}

bool read_point_file(const std::string& path, std::vector<LidarPoint>* out, ParseError* err,
                     std::vector<float>* times) {
  if (times != nullptr) times->clear();
  auto ends = [&](const char* ext) {
    const std::size_t n = std::strlen(ext);
    return path.size() >= n && path.compare(path.size() - n, n, ext) == 0;
  };
  if (ends(".pcd")) return read_pcd(path, out, err, times);
  if (ends(".bin")) return read_kitti_bin(path, out, err);
  return fail(err, path, 0, "file", "unknown point file type (.pcd or .bin)");
}

}  // namespace skyray::ports
