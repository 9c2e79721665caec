#include "apps/sweep/sweep_index.hpp"

#include <unistd.h>

#include <H5Cpp.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>

#include "apps/common/table_text.hpp"
#include "apps/sweep/point_files.hpp"
#include "core/atomic_file.hpp"
#include "core/errors.hpp"
#include "core/h5_layer.hpp"
#include "rheometer/run_file.hpp"

namespace granrheo::apps {
namespace {

namespace fs = std::filesystem;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// One column: text or numbers, one entry per point.
struct Column {
  std::string name;
  bool numeric = true;
  std::vector<double> numbers;
  std::vector<std::string> texts;
};

class Table {
 public:
  explicit Table(std::size_t rows) : rows_(rows) {}
  Column& column(const std::string& name, bool numeric) {
    for (auto& c : columns_)
      if (c.name == name) return c;
    columns_.push_back({name, numeric, std::vector<double>(numeric ? rows_ : 0, kNaN),
                        std::vector<std::string>(numeric ? 0 : rows_)});
    return columns_.back();
  }
  void set(const std::string& name, std::size_t row, double v) { column(name, true).numbers[row] = v; }
  void set(const std::string& name, std::size_t row, const std::string& v) { column(name, false).texts[row] = v; }
  const std::vector<Column>& columns() const { return columns_; }
  std::size_t rows() const { return rows_; }

 private:
  std::size_t rows_;
  std::vector<Column> columns_;
};

/// A coordinate's value as a number when it is one (TOML number text), else NaN.
double numeric_value(const std::string& text) {
  double v = kNaN;
  const auto [p, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  return ec == std::errc{} && p == text.data() + text.size() ? v : kNaN;
}

void write_csv(const std::string& path, const Table& t) {
  core::write_text_atomically(path, [&](std::ostream& o) {
    for (std::size_t c = 0; c < t.columns().size(); ++c) o << (c ? "," : "") << csv_field(t.columns()[c].name);
    o << "\n";
    for (std::size_t r = 0; r < t.rows(); ++r) {
      for (std::size_t c = 0; c < t.columns().size(); ++c) {
        const Column& col = t.columns()[c];
        o << (c ? "," : "") << (col.numeric ? csv_number(col.numbers[r]) : csv_field(col.texts[r]));
      }
      o << "\n";
    }
  }, "index");
}

void write_h5(const std::string& path, const Table& t, const SweepSpec& spec) {
  core::h5::write_file_atomically(path, [&](H5::H5File& file) {
    const auto attribute = write_text_attribute;
    attribute(file, "format", "granrheo-sweep-index");
    attribute(file, "sweep", spec.source);
    attribute(file, "scene", spec.scene);
    // Columns keep the order of the CSV (creation order tracked).
    const H5::Group points = core::h5::create_ordered_group(file, "points");
    for (const Column& c : t.columns()) {
      if (c.numeric) core::h5::write_column(points, c.name, c.numbers);
      else core::h5::write_texts(points, c.name, c.texts);
    }
  }, "index");
}

}  // namespace

IndexCounts write_sweep_index(const SweepSpec& spec) {
  const PointFiles files(spec.output);
  Table t(spec.points.size());
  IndexCounts counts;
  std::vector<std::string> messages(spec.points.size());
  // Fixed columns first, so every index starts the same way.
  for (const char* c : {"name", "status", "direction", "start_from"}) t.column(c, false);
  for (std::size_t k = 0; k < spec.points.size(); ++k)
    for (const auto& [key, value] : spec.points[k].coordinates) {
      const double v = numeric_value(value);
      if (!std::isnan(v)) t.set(key, k, v);
      else t.set(key + " (text)", k, value);
    }
  for (std::size_t k = 0; k < spec.points.size(); ++k) {
    const SweepPoint& p = spec.points[k];
    t.set("name", k, p.name);
    t.set("direction", k, p.direction);
    t.set("start_from", k, p.previous >= 0 ? spec.points[static_cast<std::size_t>(p.previous)].name : "");
    const PointStatus s = files.status(p.name);
    if (s == PointStatus::failed) {
      ++counts.failed;
      t.set("status", k, "failed");
      messages[k] = files.failure_message(p.name);
      continue;
    }
    if (s == PointStatus::pending) {
      ++counts.pending;
      t.set("status", k, "pending");
      continue;
    }
    rheometer::RunRecord r;
    try {
      r = rheometer::read_run_file(files.result(p.name));
    } catch (const InputError& e) {
      ++counts.failed;
      t.set("status", k, "unreadable");
      messages[k] = e.what();
      continue;
    }
    ++counts.done;
    t.set("status", k, "done");
    const auto attr = [&](const char* name) {
      const auto it = r.numeric_attributes.find(name);
      return it == r.numeric_attributes.end() ? kNaN : it->second;
    };
    for (const auto& v : r.results) {
      t.set(v.name, k, v.mean);
      t.set(v.name + "_error", k, v.error);
    }
    // <Fn> over the stored contacts (compressive ones) and <Fn>/(P d^2) (Eq. 8).
    double sum = 0.0;
    std::size_t contacts = 0;
    for (const auto& snap : r.snapshots)
      for (const auto& c : snap.contacts)
        if (c.normal_force > 0.0) sum += c.normal_force, ++contacts;
    if (contacts) {
      const double d = attr("diameter");
      double pressure = kNaN;
      for (const auto& v : r.results)
        if (v.name == "pressure") pressure = v.mean;
      t.set("mean_normal_force", k, sum / static_cast<double>(contacts));
      t.set("mean_normal_force_pd2", k, sum / static_cast<double>(contacts) / (pressure * d * d));
    }
    const double grains = attr("grains_free") + attr("grains_bottom_plate") + attr("grains_top_plate");
    t.set("wall_seconds", k, attr("wall_seconds"));
    t.set("cpu_seconds", k, attr("cpu_seconds"));
    t.set("steps", k, attr("steps"));
    t.set("grains", k, grains);
    t.set("particle_steps", k, grains * attr("steps"));
    const auto stop = r.text_attributes.find("stop_reason");
    if (stop != r.text_attributes.end()) messages[k] = stop->second;
  }
  for (std::size_t k = 0; k < messages.size(); ++k) t.set("message", k, messages[k]);
  write_csv((fs::path(spec.output) / "index.csv").string(), t);
  write_h5((fs::path(spec.output) / "index.h5").string(), t, spec);
  return counts;
}

}  // namespace granrheo::apps
