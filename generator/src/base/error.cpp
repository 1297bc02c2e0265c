#include "popup90/base/error.hpp"

#include <algorithm>
#include <charconv>
#include <cstdio>

namespace popup90 {

std::string fmt_len(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.3f", v);
  std::string s = buf;
  while (s.size() > 1 && s.back() == '0' && s[s.size() - 2] != '.') s.pop_back();
  if (s == "-0.0") s = "0.0";
  return s;
}

std::string fmt_short(double v) {
  std::string s = fmt_len(v);
  if (s.size() > 2 && s.compare(s.size() - 2, 2, ".0") == 0) s.resize(s.size() - 2);
  return s;
}

std::string quote_text(const std::string& s, size_t max) {
  std::string o = "\"";
  const size_t n = std::min(s.size(), max);
  for (size_t i = 0; i < n; ++i) {
    const unsigned char c = static_cast<unsigned char>(s[i]);
    if (c == '\n')
      o += "\\n";
    else if (c == '\t')
      o += "\\t";
    else if (c == '"' || c == '\\')
      o += '\\', o += static_cast<char>(c);
    else if (c < 0x20 || c == 0x7f) {
      char b[8];
      std::snprintf(b, sizeof b, "\\u%04x", c);
      o += b;
    } else
      o += static_cast<char>(c);
  }
  return o + (s.size() > max ? "...\"" : "\"");
}

std::string fmt_exact(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v == 0 ? 0.0 : v);  // no "-0"
  return std::string(buf, r.ptr);
}

}  // namespace popup90
