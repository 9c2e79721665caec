// Sweep files: TOML in, the list of points and work units out (docs/sweep.md).
#include "apps/sweep/sweep_spec.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cerrno>
#include <charconv>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <numeric>
#include <optional>
#include <set>
#include <sstream>
#include <tuple>
#include <toml++/toml.h>

#include "core/errors.hpp"
#include "core/toml_reader.hpp"

namespace granrheo::apps {
namespace {

namespace fs = std::filesystem;

using core::quote;
using core::toml_literal;

/// A value as a file-name fragment: letters, digits, '.', '+' and '-' only.
std::string name_fragment(const std::string& text) {
  std::string out;
  for (char c : text) {
    const bool keep = std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '+' || c == '-' || c == '_';
    if (keep) out += c;
    else if (!out.empty() && out.back() != '-') out += '-';
  }
  while (!out.empty() && out.back() == '-') out.pop_back();
  return out.empty() ? "x" : out;
}

std::string hash_text(const std::string& s) {
  std::uint64_t h = 1469598103934665603ull;  // FNV-1a
  for (unsigned char c : s) h = (h ^ c) * 1099511628211ull;
  char buf[17];
  std::snprintf(buf, sizeof buf, "%08llx", static_cast<unsigned long long>(h & 0xffffffffull));
  return buf;
}

class SweepReader {
 public:
  SweepReader(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void fail(const std::string& message) const { throw InputError(source_ + ": " + message); }

  void check_keys(const toml::table& t, const std::string& where, const std::vector<std::string>& allowed) const {
    for (const auto& [k, v] : t) {
      (void)v;
      const std::string key(k.str());
      if (std::find(allowed.begin(), allowed.end(), key) != allowed.end()) continue;
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      fail((where.empty() ? key : where + "." + key) + " is not a known sweep key: allowed " +
           (where.empty() ? "at the top level " : "in [" + where + "] ") + list);
    }
  }

  std::vector<std::string> strings(const toml::table& t, const std::string& key, const std::string& where) const {
    std::vector<std::string> out;
    const toml::node* n = t.get(key);
    if (!n) return out;
    const std::string full = where.empty() ? key : where + "." + key;
    const auto* a = n->as_array();
    if (!a) fail(full + " = " + toml_literal(*n) + " has the wrong type: expected an array of strings");
    for (const auto& e : *a) {
      if (!e.is_string()) fail(full + " = " + toml_literal(*n) + " has the wrong type: expected an array of strings");
      out.push_back(e.as_string()->get());
    }
    return out;
  }

  std::string string(const toml::table& t, const std::string& key, const std::string& where,
                     const std::vector<std::string>& allowed = {}) const {
    const toml::node* n = t.get(key);
    const std::string full = where.empty() ? key : where + "." + key;
    if (!n) return "";
    if (!n->is_string()) fail(full + " = " + toml_literal(*n) + " has the wrong type: expected a string");
    const std::string v = n->as_string()->get();
    if (!allowed.empty() && std::find(allowed.begin(), allowed.end(), v) == allowed.end()) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + quote(a);
      fail(full + " = " + quote(v) + " is not allowed: allowed " + list);
    }
    if (v.empty()) fail(full + " = \"\" is not allowed: allowed a non-empty string");
    return v;
  }

 private:
  std::string source_;
};

/// Every combination of the axes' values, the first axis slowest.
std::vector<std::vector<std::size_t>> grid_indices(const std::vector<std::size_t>& sizes) {
  std::vector<std::vector<std::size_t>> out;
  if (sizes.empty()) return out;
  std::vector<std::size_t> idx(sizes.size(), 0);
  for (;;) {
    out.push_back(idx);
    std::size_t a = sizes.size();
    while (a > 0) {
      --a;
      if (++idx[a] < sizes[a]) break;
      idx[a] = 0;
      if (a == 0) return out;
    }
  }
}

void name_points(std::vector<SweepPoint>& points) {
  std::map<std::string, int> count;
  for (auto& p : points) {
    if (!p.name.empty()) continue;
    std::string name;
    for (const auto& [key, value] : p.coordinates) {
      const auto dot = key.rfind('.');
      if (!name.empty()) name += '_';
      name.append(key, dot == std::string::npos ? 0 : dot + 1);
      name += '-';
      name += name_fragment(value);
    }
    if (name.empty()) name = "base";
    if (!p.direction.empty()) name += "_" + p.direction;
    p.name = name;
  }
  for (const auto& p : points) ++count[p.name];
  for (auto& p : points) {
    if (count[p.name] > 1 || p.name.size() > 160) {
      std::string all;
      for (const auto& o : p.overrides) all += o + "\n";
      p.name = p.name.substr(0, 150) + "-" + hash_text(all + p.direction);
    }
  }
}

/// One grid of points (its [grid] and [chain] in `table`, `at` naming the table in messages),
/// with `extra` overrides before the grid's; `group` names the sub-sweep ("" at the top).
void add_grid(SweepSpec& spec, const SweepReader& r, const toml::table& table, const std::string& at,
              const std::vector<std::string>& extra, const std::string& group) {
  std::vector<std::string> axes, chained;
  std::string chain_key;
  // The grid.
  std::vector<std::vector<std::string>> values;  // per axis, TOML text of each value
  std::vector<std::vector<double>> numeric;      // per axis, the value as a number (NaN if not)
  if (const toml::node* g = table.get("grid")) {
    const auto* t = g->as_table();
    if (!t) r.fail(at + "grid has the wrong type: expected a table of key = [values]");
    // In the order written (a TOML table iterates in key order).
    std::vector<std::tuple<std::uint32_t, std::uint32_t, std::string>> written;
    for (const auto& [k, v] : *t) written.emplace_back(k.source().begin.line, k.source().begin.column, std::string(k.str()));
    std::sort(written.begin(), written.end());
    for (const auto& [line, column, key] : written) {
      (void)line, (void)column;
      const toml::node& v = *t->get(key);
      const auto* a = v.as_array();
      if (!a) r.fail(at + "grid.\"" + key + "\" = " + toml_literal(v) + " has the wrong type: expected an array of values");
      if (a->empty()) r.fail(at + "grid.\"" + key + "\" = [] is empty: allowed an array of at least one value");
      if (key.empty() || key[0] == '~' || key.find('=') != std::string::npos)
        r.fail(at + "grid key \"" + key + "\" is not allowed: allowed a scene key such as drive.inertial_number");
      axes.push_back(key);
      values.emplace_back();
      numeric.emplace_back();
      for (const auto& e : *a) {
        values.back().push_back(toml_literal(e));
        numeric.back().push_back(e.is_number() ? e.value<double>().value_or(0.0) : std::nan(""));
      }
    }
    if (axes.empty()) r.fail(at + "grid is empty: give at least one key = [values]");
  }

  // Chaining along one axis of the grid.
  std::string direction;
  if (const toml::node* c = table.get("chain")) {
    const auto* t = c->as_table();
    if (!t) r.fail(at + "chain has the wrong type: expected a table (key, direction, set)");
    r.check_keys(*t, at + "chain", {"key", "direction", "set"});
    chain_key = r.string(*t, "key", at + "chain");
    if (chain_key.empty()) r.fail(at + "chain.key is missing: give the grid axis to chain along");
    if (std::find(axes.begin(), axes.end(), chain_key) == axes.end()) {
      std::string list;
      for (const auto& a : axes) list += (list.empty() ? "" : ", ") + quote(a);
      r.fail(at + "chain.key = " + quote(chain_key) + " is not a grid axis: allowed " +
             (list.empty() ? "none (no grid here)" : list));
    }
    direction = r.string(*t, "direction", at + "chain", {"up", "down", "both"});
    if (direction.empty()) direction = "up";
    chained = r.strings(*t, "set", at + "chain");
  }

  const auto make_point = [&](const std::vector<std::size_t>& idx, const std::string& dir) {
    SweepPoint p;
    p.direction = dir;
    p.overrides = extra;
    p.chained_overrides = chained;
    if (!group.empty()) p.coordinates.emplace_back("sweep", quote(group));
    for (std::size_t a = 0; a < idx.size(); ++a) {
      p.overrides.push_back(axes[a] + "=" + values[a][idx[a]]);
      p.coordinates.emplace_back(axes[a], values[a][idx[a]]);
    }
    return p;
  };

  std::vector<std::size_t> sizes;
  for (const auto& v : values) sizes.push_back(v.size());
  const auto combos = grid_indices(sizes);
  if (chain_key.empty()) {
    for (const auto& idx : combos) {
      spec.units.push_back({static_cast<int>(spec.points.size())});
      spec.points.push_back(make_point(idx, ""));
    }
  } else {
    const std::size_t ca = std::find(axes.begin(), axes.end(), chain_key) - axes.begin();
    // Order along the chained axis: by value where every value is a number, else as written.
    std::vector<std::size_t> order(sizes[ca]);
    std::iota(order.begin(), order.end(), 0);
    if (std::none_of(numeric[ca].begin(), numeric[ca].end(), [](double v) { return std::isnan(v); }))
      std::stable_sort(order.begin(), order.end(), [&](auto a, auto b) { return numeric[ca][a] < numeric[ca][b]; });
    std::vector<std::vector<std::size_t>> groups;  // combos with the chained axis at 0
    for (const auto& idx : combos)
      if (idx[ca] == 0) groups.push_back(idx);
    for (auto idx : groups) {
      const auto add_chain = [&](const std::vector<std::size_t>& along, const std::string& dir, int previous) {
        for (std::size_t k : along) {
          idx[ca] = k;
          SweepPoint p = make_point(idx, direction == "both" ? dir : "");
          p.previous = previous;
          previous = static_cast<int>(spec.points.size());
          spec.units.back().push_back(previous);
          spec.points.push_back(std::move(p));
        }
        return previous;
      };
      spec.units.emplace_back();
      std::vector<std::size_t> down(order.rbegin(), order.rend());
      if (direction == "up") add_chain(order, "up", -1);
      if (direction == "down") add_chain(down, "down", -1);
      if (direction == "both") add_chain(down, "down", add_chain(order, "up", -1));
    }
  }

}

}  // namespace

SweepSpec parse_sweep(std::string_view text, std::string_view source, const std::string& base_dir,
                      const std::string& output) {
  SweepSpec spec;
  spec.source = std::string(source);
  const SweepReader r(spec.source);
  const toml::table root = core::parse_toml(text, spec.source);
  r.check_keys(root, "", {"scene", "output", "set", "unset", "grid", "chain", "sweeps", "points"});

  spec.scene = r.string(root, "scene", "");
  if (spec.scene.empty()) r.fail("scene is missing: give the base scene file, e.g. scene = \"quick.toml\"");
  if (fs::path(spec.scene).is_relative() && !base_dir.empty()) spec.scene = (fs::path(base_dir) / spec.scene).string();
  spec.output = output.empty() ? r.string(root, "output", "") : output;
  if (spec.output.empty()) r.fail("output is missing: give the output folder (output = \"DIR\" or --out DIR)");

  for (const auto& k : r.strings(root, "unset", "")) spec.base_overrides.push_back("~" + k);
  for (const auto& s : r.strings(root, "set", "")) spec.base_overrides.push_back(s);

  add_grid(spec, r, root, "", {}, "");
  // Sub-sweeps: several grids (each with its own overrides and chain) in one sweep.
  if (const toml::node* n = root.get("sweeps")) {
    const auto* a = n->as_array();
    if (!a || !a->is_array_of_tables())
      r.fail("sweeps has the wrong type: expected an array of tables ([[sweeps]] with name, set, grid, chain)");
    std::size_t k = 0;
    for (const auto& e : *a) {
      const auto& t = *e.as_table();
      const std::string where = "sweeps[" + std::to_string(k++) + "]";
      r.check_keys(t, where, {"name", "set", "unset", "grid", "chain"});
      const std::string name = r.string(t, "name", where);
      if (name.empty() || name_fragment(name) != name)
        r.fail(where + ".name = " + quote(name) + " is not allowed: allowed a non-empty name of letters, digits, '.', '+', '-', '_'");
      if (!t.contains("grid")) r.fail(where + " has no grid: give " + where + ".grid = { key = [values] }");
      std::vector<std::string> extra;
      for (const auto& u : r.strings(t, "unset", where)) extra.push_back("~" + u);
      for (const auto& v : r.strings(t, "set", where)) extra.push_back(v);
      add_grid(spec, r, t, where + ".", extra, name);
    }
  }

  // Explicit points.
  if (const toml::node* n = root.get("points")) {
    const auto* a = n->as_array();
    if (!a || !a->is_array_of_tables())
      r.fail("points has the wrong type: expected an array of tables ([[points]] with set = [...])");
    std::size_t k = 0;
    for (const auto& e : *a) {
      const auto& t = *e.as_table();
      const std::string where = "points[" + std::to_string(k++) + "]";
      r.check_keys(t, where, {"set", "unset", "name"});
      SweepPoint p;
      p.name = r.string(t, "name", where);
      if (!p.name.empty() && name_fragment(p.name) != p.name)
        r.fail(where + ".name = " + quote(p.name) + " is not allowed: allowed letters, digits, '.', '+', '-', '_'");
      for (const auto& u : r.strings(t, "unset", where)) {
        p.overrides.push_back("~" + u);
        p.coordinates.emplace_back("~" + u, "");
      }
      for (const auto& s : r.strings(t, "set", where)) {
        p.overrides.push_back(s);
        const auto eq = s.find('=');
        p.coordinates.emplace_back(s.substr(0, eq), eq == std::string::npos ? "" : s.substr(eq + 1));
      }
      if (p.overrides.empty() && p.name.empty())
        r.fail(where + " is empty: give set = [\"section.key=value\", ...] or a name");
      spec.units.push_back({static_cast<int>(spec.points.size())});
      spec.points.push_back(std::move(p));
    }
  }
  if (spec.points.empty())
    r.fail("the sweep has no points: give a [grid] of key = [values], [[sweeps]] or [[points]] tables");
  name_points(spec.points);
  return spec;
}

SweepSpec load_sweep(const std::string& path, const std::string& output) {
  return parse_sweep(core::read_text_file(path), path, fs::path(path).parent_path().string(), output);
}

std::vector<std::string> point_overrides(const SweepSpec& spec, int k, const std::string& result,
                                         const std::string& start_from) {
  const SweepPoint& p = spec.points.at(static_cast<std::size_t>(k));
  std::vector<std::string> o = spec.base_overrides;
  o.insert(o.end(), p.overrides.begin(), p.overrides.end());
  if (!start_from.empty()) {
    o.insert(o.end(), p.chained_overrides.begin(), p.chained_overrides.end());
    o.push_back("run.start_from=" + quote(start_from));
  }
  o.push_back("output.file=" + quote(result));
  return o;
}

std::vector<rheometer::Scene> check_points(const SweepSpec& spec) {
  std::vector<rheometer::Scene> scenes;
  for (std::size_t k = 0; k < spec.points.size(); ++k) {
    const SweepPoint& p = spec.points[k];
    const auto check = [&](const std::string& start_from) {
      try {
        return rheometer::load_scene(spec.scene, point_overrides(spec, static_cast<int>(k), "point.h5", start_from));
      } catch (const InputError& e) {
        throw InputError(spec.source + ": point " + std::to_string(k + 1) + " of " +
                         std::to_string(spec.points.size()) + " (" + p.name + "): " + e.what());
      }
    };
    scenes.push_back(check(""));
    if (p.previous >= 0) check("previous.h5");
  }
  return scenes;
}

}  // namespace granrheo::apps
