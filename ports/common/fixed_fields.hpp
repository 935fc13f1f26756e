// Strict fixed-column field parsing for RINEX-like text: a field is blank or a
// complete finite number; anything else (NaN, inf, stray letters) is an error.
#pragma once
#include <string>
#include <vector>

namespace skyray::ports {

/// Columns [col, col+width) of line (short lines are blank-padded).
std::string column(const std::string& line, std::size_t col, std::size_t width);
bool is_blank(const std::string& s);
/// Parse a real number, accepting Fortran 'D'/'d' exponents. blank -> *value = 0, *blank = true.
bool parse_real(const std::string& text, double* value, bool* blank = nullptr);
bool parse_int(const std::string& text, long* value, bool* blank = nullptr);
std::string trim(const std::string& s);
/// The sep-separated fields of one CSV line (no quoting; CRs dropped).
std::vector<std::string> split_csv(const std::string& line, char sep = ',');

}  // namespace skyray::ports
