#pragma once
// RINEX text written column by column, for tests that make their own observation files.
#include <cstdio>
#include <string>

namespace canyon::test {

// A header line: `content` in columns 1-60, its label in 61-80.
inline std::string rinex_header_line(const std::string& content, const std::string& label) {
  char buf[128];
  std::snprintf(buf, sizeof buf, "%-60.60s%-20.20s\n", content.c_str(), label.c_str());
  return buf;
}

// One observation field: F14.3, then the loss-of-lock and signal-strength digits (blank for 0).
inline std::string rinex_obs_field(double value, int lli = 0, int ssi = 0) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%14.3f%c%c", value, lli ? '0' + lli : ' ', ssi ? '0' + ssi : ' ');
  return buf;
}

}  // namespace canyon::test
