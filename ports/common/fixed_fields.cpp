#include "ports/common/fixed_fields.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>

namespace skyray::ports {

std::string column(const std::string& line, std::size_t col, std::size_t width) {
  if (col >= line.size()) return std::string(width, ' ');
  std::string s = line.substr(col, width);
  if (s.size() < width) s.append(width - s.size(), ' ');
  return s;
}

bool is_blank(const std::string& s) {
  for (char c : s)
    if (c != ' ' && c != '\t' && c != '\r' && c != '\n') return false;
  return true;
}

std::string trim(const std::string& s) {
  std::size_t b = 0, e = s.size();
  while (b < e && (s[b] == ' ' || s[b] == '\t' || s[b] == '\r' || s[b] == '\n')) ++b;
  while (e > b && (s[e - 1] == ' ' || s[e - 1] == '\t' || s[e - 1] == '\r' || s[e - 1] == '\n')) --e;
  return s.substr(b, e - b);
}

bool parse_real(const std::string& text, double* value, bool* blank) {
  std::string t = trim(text);
  if (blank != nullptr) *blank = t.empty();
  if (t.empty()) {
    *value = 0.0;
    return true;
  }
  for (char& c : t) {
    if (c == 'D' || c == 'd') c = 'E';
    const bool okc = (c >= '0' && c <= '9') || c == '.' || c == '-' || c == '+' || c == 'E' || c == 'e';
    if (!okc) return false;  // rejects "nan", "inf", letters, embedded blanks
  }
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(t.c_str(), &end);
  if (end == t.c_str() || *end != '\0' || errno == ERANGE || !std::isfinite(v)) return false;
  *value = v;
  return true;
}

bool parse_int(const std::string& text, long* value, bool* blank) {
  const std::string t = trim(text);
  if (blank != nullptr) *blank = t.empty();
  if (t.empty()) {
    *value = 0;
    return true;
  }
  errno = 0;
  char* end = nullptr;
  const long v = std::strtol(t.c_str(), &end, 10);
  if (end == t.c_str() || *end != '\0' || errno == ERANGE) return false;
  *value = v;
  return true;
}

std::vector<std::string> split_csv(const std::string& line, char sep) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : line) {
    if (c == sep) {
      out.push_back(cur);
      cur.clear();
    } else if (c != '\r') {
      cur += c;
    }
  }
  out.push_back(cur);
  return out;
}

}  // namespace skyray::ports
