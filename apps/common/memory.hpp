#pragma once
// Peak resident memory of this process, for memory reports.
#include <fstream>
#include <string>

namespace granrheo::apps {

/// [bytes] a field of /proc/self/status such as "VmHWM:" (peak) or "VmRSS:" (0 if absent).
inline long status_bytes(const std::string& field) {
  std::ifstream in("/proc/self/status");
  std::string key;
  while (in >> key) {
    if (key == field) {
      long kb = 0;
      in >> kb;
      return kb * 1024;
    }
    std::getline(in, key);
  }
  return 0;
}

/// [bytes] peak resident memory since start or since the last reset_peak_rss().
inline long peak_rss_bytes() { return status_bytes("VmHWM:"); }
inline long current_rss_bytes() { return status_bytes("VmRSS:"); }

/// Resets the peak to the current resident size (Linux >= 4.0); false where unsupported.
inline bool reset_peak_rss() {
  std::ofstream out("/proc/self/clear_refs");
  out << "5";
  return static_cast<bool>(out.flush());
}

}  // namespace granrheo::apps
