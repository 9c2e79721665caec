// The event queue against a brute-force minimum: random keys over many orders of magnitude
// of rate, keys moved earlier and later, `never`, bursts at one instant, far keys, and a
// shift of every key.
#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <random>

#include "core/event_queue.hpp"

using granrheo::core::EventQueue;

namespace {

// The earliest key and whether the queue's top holds it (ties: any grain with that key).
void require_top_is_minimum(const EventQueue& q, const std::vector<double>& key) {
  const double least = *std::min_element(key.begin(), key.end());
  REQUIRE(q.top_key() == least);
  if (least < EventQueue::never) REQUIRE(key[q.top()] == least);
}

}  // namespace

TEST_CASE("The event queue always gives the earliest key", "[core][event_driven][queue]") {
  for (std::size_t n : {1u, 2u, 7u, 300u, 5000u}) {
    std::mt19937_64 rng(n);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    EventQueue q;
    q.reset(n);
    std::vector<double> key(n, EventQueue::never);
    require_top_is_minimum(q, key);
    double now = 0.0, scale = 1e-3;  // [s] the mean time to a grain's next event
    for (std::size_t i = 0; i < n; ++i) {
      key[i] = now + scale * -std::log(1.0 - u(rng));
      q.update(static_cast<std::uint32_t>(i), key[i]);
    }
    require_top_is_minimum(q, key);
    for (int event = 0; event < 40000; ++event) {
      // Process the earliest like the engine does: time moves to it and it gets a new key.
      const std::uint32_t i = q.top();
      if (q.top_key() < EventQueue::never) now = q.top_key();
      if (event % 5000 == 2500) scale *= 1e3;   // the event rate falls a thousandfold...
      if (event % 5000 == 4999) scale *= 1e-4;  // ...and rises tenthousandfold
      const double r = u(rng);
      double t;
      if (r < 0.02) t = EventQueue::never;
      else if (r < 0.05) t = now;                       // a burst at this instant
      else if (r < 0.07) t = now + 1e4 * scale;          // far: the overflow list
      else t = now + scale * -std::log(1.0 - u(rng));
      key[i] = t;
      q.update(i, t);
      // Another grain's key moved earlier or later (a partner's collision).
      const auto j = static_cast<std::uint32_t>(std::min<std::size_t>(n - 1, static_cast<std::size_t>(u(rng) * n)));
      if (u(rng) < 0.5) {
        key[j] = std::max(now, key[j] < EventQueue::never ? key[j] - scale * u(rng) : now + scale);
        q.update(j, key[j]);
      }
      if (event % 10000 == 9999) {  // re-basing the clock
        const double shift = now;
        for (double& k : key) k -= shift;
        q.shift(shift);
        now = 0.0;
      }
      require_top_is_minimum(q, key);
      for (std::size_t k = 0; k < std::min<std::size_t>(n, 4); ++k) REQUIRE(q.key(static_cast<std::uint32_t>(k)) == key[k]);
    }
  }
}
