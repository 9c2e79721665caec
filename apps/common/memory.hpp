#pragma once
// Peak resident memory of this process, for memory reports.
#include <fstream>
#include <string>

namespace granrheo::apps {

/// [bytes] VmHWM from /proc/self/status (0 where unavailable).
inline long peak_rss_bytes() {
  std::ifstream in("/proc/self/status");
  std::string key;
  while (in >> key) {
    if (key == "VmHWM:") {
      long kb = 0;
      in >> kb;
      return kb * 1024;
    }
    std::getline(in, key);
  }
  return 0;
}

}  // namespace granrheo::apps
