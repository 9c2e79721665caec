#include "core/prefetch.hpp"

#include <exception>
#include <fstream>
#include <string>

#include <unistd.h>

namespace granrheo::core {

std::size_t cache_bytes_of_level(int level) {
  for (int index = 0; index < 8; ++index) {
    const std::string dir = "/sys/devices/system/cpu/cpu0/cache/index" + std::to_string(index) + "/";
    std::ifstream level_file(dir + "level"), type_file(dir + "type"), size_file(dir + "size");
    int l = 0;
    std::string type, size;
    if (!(level_file >> l) || !(type_file >> type) || !(size_file >> size)) break;
    if (l != level || type == "Instruction" || size.empty()) continue;
    const char unit = size.back();  // "1024K", "32768K", "32M"
    const std::size_t scale = unit == 'K' ? std::size_t{1} << 10 : unit == 'M' ? std::size_t{1} << 20 : 1;
    try {
      return static_cast<std::size_t>(std::stoul(size)) * scale;
    } catch (const std::exception&) {
      return 0;
    }
  }
  return 0;
}

std::size_t core_cache_bytes() {
  static const std::size_t bytes = [] {
    if (const std::size_t b = cache_bytes_of_level(2)) return b;
    const long l2 = sysconf(_SC_LEVEL2_CACHE_SIZE);
    return l2 > 0 ? static_cast<std::size_t>(l2) : std::size_t{1} << 20;
  }();
  return bytes;
}

std::size_t shared_cache_bytes() {
  static const std::size_t bytes = [] {
    const std::size_t b = cache_bytes_of_level(3);
    return b > 0 ? b : std::size_t{32} << 20;
  }();
  return bytes;
}

}  // namespace granrheo::core
