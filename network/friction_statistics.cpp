#include "network/friction_statistics.hpp"

#include <cmath>

#include "core/errors.hpp"
#include "network/force_statistics.hpp"

namespace granrheo::network {

FrictionStatistics friction_statistics(const ContactGraph& graph,
                                       const std::vector<ContactEdge>& contacts,
                                       std::optional<double> high_friction_threshold) {
  require(!contacts.empty(), "network friction contacts", 0, "at least one contact in the sample");
  FrictionStatistics s;
  s.contacts = contacts.size();
  const double n = static_cast<double>(contacts.size());
  double sum = 0.0;
  std::size_t sliding = 0, high = 0;
  for (const ContactEdge e : contacts) {
    const ContactProperties& c = graph[e];
    sum += c.friction_coefficient;
    sliding += c.sliding;
    if (high_friction_threshold) high += c.friction_coefficient > *high_friction_threshold;
  }
  s.effective_friction = sum / n;
  double squares = 0.0;
  for (const ContactEdge e : contacts) {
    const double d = graph[e].friction_coefficient - s.effective_friction;
    squares += d * d;
  }
  s.effective_friction_error =
      contacts.size() > 1 ? std::sqrt(squares / (n - 1.0) / n) : ForceStatistics::undefined;
  const Fraction slide = fraction_of(sliding, contacts.size());
  s.fraction_sliding = slide.value;
  s.fraction_sliding_error = slide.error;
  if (high_friction_threshold) {
    const Fraction hi = fraction_of(high, contacts.size());
    s.fraction_high_friction = hi.value;
    s.fraction_high_friction_error = hi.error;
  }
  return s;
}

}  // namespace granrheo::network
