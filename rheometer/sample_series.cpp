#include "rheometer/sample_series.hpp"

#include <algorithm>

namespace granrheo::rheometer {

void SampleSeries::push(Sample s) {
  for (const SampleColumn& c : sample_columns) (this->*c.column).push_back(s.*c.value);
  velocity_profile.push_back(std::move(s.velocity_profile));
  volume_fraction_profile.push_back(std::move(s.volume_fraction_profile));
}

TimeSeries SampleSeries::table() const {
  TimeSeries t;
  for (const SampleColumn& c : sample_columns) {
    t.names.emplace_back(c.name);
    t.units.emplace_back(c.unit);
    t.columns.push_back(this->*c.column);
  }
  return t;
}

SampleSeries SampleSeries::from_table(const TimeSeries& t) {
  SampleSeries s;
  for (const SampleColumn& c : sample_columns) {
    const auto it = std::find(t.names.begin(), t.names.end(), c.name);
    if (it == t.names.end()) {
      if (!c.optional) throw InputError(std::string("run file series: no column ") + c.name);
      (s.*c.column).assign(t.columns.empty() ? 0 : t.columns.front().size(), 0.0);
      continue;
    }
    s.*c.column = t.columns[static_cast<std::size_t>(it - t.names.begin())];
  }
  return s;
}

SampleSeries SampleSeries::prefix(std::size_t n) const {
  SampleSeries s = *this;
  for (const SampleColumn& c : sample_columns) (s.*c.column).resize(std::min(n, (s.*c.column).size()));
  auto cut = [&](std::vector<std::vector<double>>& p) { p.resize(std::min(n, p.size())); };
  cut(s.velocity_profile), cut(s.volume_fraction_profile);
  return s;
}

}  // namespace granrheo::rheometer
