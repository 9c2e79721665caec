#pragma once
// Software prefetches of the engines' scattered loads (a grain's partners), and the cache
// sizes that decide where they pay: they hide the latency of loads from beyond a cache, and
// only cost instructions where the data sit in it (docs/rigid.md, docs/numerics.md).
// Prefetches never change results.
#include <cstddef>

namespace granrheo::core {

/// `automatic`: where the engine's state outgrows the cache its loads would otherwise hit
/// (each engine says which); `always` and `never` for measurements and tests.
enum class Prefetch { automatic, always, never };

/// [B] the data cache of a level (2, 3) as CPU 0 sees it, from sysfs (what lscpu reports);
/// 0 where the system does not say. (glibc's sysconf gives the whole socket's L3 on some AMD
/// parts: 384 MB for a core complex's 32 MB.)
std::size_t cache_bytes_of_level(int level);
/// [B] the core's own cache (L2); 1 MB where the system does not say.
std::size_t core_cache_bytes();
/// [B] the cache the cores share (L3); 32 MB where the system does not say.
std::size_t shared_cache_bytes();

/// Whether `prefetch` turns the prefetches on for a state of `state_bytes` [B] whose loads
/// would otherwise hit a cache of `cache_bytes` [B].
inline bool prefetch_on(Prefetch prefetch, std::size_t state_bytes, std::size_t cache_bytes) {
  return prefetch == Prefetch::always || (prefetch == Prefetch::automatic && state_bytes > cache_bytes);
}

}  // namespace granrheo::core
