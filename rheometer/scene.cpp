// Scene files: TOML in, a validated Scene out (docs/scene.md is the reference of every key).
// Every mistake is an InputError with one line that names the file, the dotted key, the value
// and what is allowed.
#include "rheometer/scene.hpp"

#include "rheometer/engine_capabilities.hpp"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <optional>
#include <sstream>
#include <toml++/toml.h>
#include <utility>

#include "contact/model_choice.hpp"
#include "core/errors.hpp"

namespace granrheo::rheometer {
namespace {

// ----------------------------------------------------------------------------------------
// Formatting

std::string one_line(std::string s) {
  for (char& c : s)
    if (c == '\n' || c == '\r') c = ' ';
  return s;
}

/// Shortest text that reads back as the same double.
std::string format_double(double v) {
  char buf[64];
  auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
  if (ec != std::errc{}) return "?";
  std::string out(buf, end);
  // 1e+07 -> 1e7, 5e-04 -> 5e-4
  const auto e = out.find('e');
  if (e != std::string::npos) {
    std::string exponent = out.substr(e + 1);
    const bool negative = !exponent.empty() && exponent[0] == '-';
    if (!exponent.empty() && (exponent[0] == '+' || exponent[0] == '-')) exponent.erase(0, 1);
    exponent.erase(0, std::min(exponent.find_first_not_of('0'), exponent.size() - 1));
    out = out.substr(0, e + 1) + (negative ? "-" : "") + exponent;
  }
  return out;
}

/// A double as a TOML float literal (always with '.', 'e', "inf" or "nan").
std::string toml_double(double v) {
  std::string s = format_double(v);
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
  return s;
}

/// A TOML basic string literal.
std::string quote(std::string_view s) {
  std::string out = "\"";
  for (unsigned char c : s) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\r': out += "\\r"; break;
      case '\t': out += "\\t"; break;
      default:
        if (c < 0x20 || c == 0x7f) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", c);
          out += buf;
        } else {
          out += static_cast<char>(c);
        }
    }
  }
  return out + "\"";
}

/// A node as it would be written in TOML, on one line and at most about 80 characters.
std::string show(const toml::node& n) {
  std::string s;
  switch (n.type()) {
    case toml::node_type::string: s = quote(n.as_string()->get()); break;
    case toml::node_type::integer: s = std::to_string(n.as_integer()->get()); break;
    case toml::node_type::floating_point: s = format_double(n.as_floating_point()->get()); break;
    case toml::node_type::boolean: s = n.as_boolean()->get() ? "true" : "false"; break;
    case toml::node_type::array: {
      s = "[";
      bool first = true;
      for (const auto& e : *n.as_array()) {
        s += (first ? "" : ", ") + show(e);
        first = false;
      }
      s += "]";
      break;
    }
    case toml::node_type::table: {
      s = "{";
      bool first = true;
      for (const auto& [k, v] : *n.as_table()) {
        s += (first ? " " : ", ") + std::string(k.str()) + " = " + show(v);
        first = false;
      }
      s += first ? "}" : " }";
      break;
    }
    default: {
      std::ostringstream os;
      n.visit([&](const auto& v) {
        if constexpr (toml::is_date<decltype(v)> || toml::is_time<decltype(v)> ||
                      toml::is_date_time<decltype(v)>)
          os << v;
      });
      s = os.str();
    }
  }
  if (s.size() > 80) s = s.substr(0, 77) + "...";
  return one_line(s);
}

std::string join(const std::vector<std::string>& items, std::string_view sep = ", ") {
  std::string out;
  for (std::size_t i = 0; i < items.size(); ++i) out += (i ? std::string(sep) : "") + items[i];
  return out;
}

std::string trim(std::string_view s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string_view::npos) return {};
  const auto e = s.find_last_not_of(" \t");
  return std::string(s.substr(b, e - b + 1));
}

// ----------------------------------------------------------------------------------------
// Did you mean?

std::size_t levenshtein(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      const std::size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + cost});
      diagonal = up;
    }
  }
  return row[b.size()];
}

/// The closest candidate within max(2, len/3) edits (and fewer edits than the key has
/// characters, so that "ab" is not "mu"); ties go to the first candidate.
std::optional<std::string> closest(std::string_view key, const std::vector<std::string>& candidates) {
  const std::size_t limit = std::max<std::size_t>(2, key.size() / 3);
  std::optional<std::string> best;
  std::size_t best_distance = std::numeric_limits<std::size_t>::max();
  for (const auto& c : candidates) {
    const std::size_t d = levenshtein(key, c);
    if (d <= limit && d < std::max(key.size(), c.size()) && d < best_distance) {
      best = c;
      best_distance = d;
    }
  }
  return best;
}

// ----------------------------------------------------------------------------------------
// The keys a scene may hold

struct TableSchema {
  std::string path;                 ///< "" for the top level, else e.g. "drive.servo"
  std::vector<std::string> keys;    ///< values
  std::vector<std::string> tables;  ///< sub-tables
};

const std::vector<TableSchema>& schema() {
  static const std::vector<TableSchema> tables = {
      {"", {"preset", "seed", "threads"},
       {"grains", "material", "friction", "cell", "drive", "time", "engine", "run", "output"}},
      {"grains", {"diameter", "polydispersity", "density"}, {}},
      {"material", {"youngs_modulus", "poisson_ratio", "restitution", "tangential_damping_ratio"}, {}},
      {"friction",
       {"law", "mu", "mu1", "mu2", "critical_force", "critical_force_pd2", "critical_force_ed2",
        "transition_width_ratio", "speed_law", "speed_combine", "speed_a", "speed_v0", "speed_table_v",
        "speed_table_value", "speed_max", "table_forces", "table_speeds", "table_mu"},
       {}},
      {"cell", {"lx_d", "ly_d", "height_d", "plate_thickness_d", "packing_fraction", "boundary", "packing_overlap_d"}, {}},
      {"drive", {"mode", "pressure", "volume_fraction", "top_velocity", "inertial_number", "shear_rate",
                 "shear_stress", "initial_shear_rate"},
       {"servo"}},
      {"drive.servo", {"integrator", "mass_ratio", "damping_ratio", "layer_stiffness", "relative_tolerance"}, {}},
      {"time", {"dt_fraction", "time_step", "skin_d"}, {}},
      {"engine", {"kind", "tangential_restitution", "tc_model", "tc_friction", "tc_smooth_below", "sliding_impulse", "auto_rigid_below"}, {}},
      {"run",
       {"strain", "transient_strain", "target_relative_error", "sample_strain", "central_exclusion_d",
        "profile_bin_d", "progress_seconds", "start_from"},
       {}},
      {"output", {"file", "snapshot_strain", "snapshot_contacts", "checkpoint_minutes"}, {}},
  };
  return tables;
}

const TableSchema* schema_of(std::string_view path) {
  for (const auto& t : schema())
    if (t.path == path) return &t;
  return nullptr;
}

/// Keys people reach for that live elsewhere.
std::optional<std::string> moved_key(std::string_view full) {
  if (full == "material.density") return "grains.density";
  if (full == "grains.youngs_modulus" || full == "grains.poisson_ratio" ||
      full == "grains.restitution")
    return "material." + std::string(full.substr(7));
  if (full == "friction.mu_p") return "friction.mu";
  return std::nullopt;
}

std::string dotted(std::string_view path, std::string_view key) {
  return path.empty() ? std::string(key) : std::string(path) + "." + std::string(key);
}

// ----------------------------------------------------------------------------------------
// Messages

struct Override {
  std::string key;   ///< dotted key it sets
  std::string text;  ///< as given
};

class Context {
 public:
  explicit Context(std::string source) : source_(std::move(source)) {}

  void add_override(std::string key, std::string text) { overrides_.push_back({std::move(key), std::move(text)}); }

  /// The file, and the last --set that touched one of `keys` (the key, a table above it or a
  /// key below it).
  std::string where(std::initializer_list<std::string_view> keys) const {
    for (auto it = overrides_.rbegin(); it != overrides_.rend(); ++it) {
      for (std::string_view k : keys) {
        const std::string& o = it->key;
        const bool touches = o == k || (o.size() < k.size() && k.starts_with(o) && k[o.size()] == '.') ||
                             (k.size() < o.size() && o.starts_with(k) && o[k.size()] == '.');
        if (touches)
          return source_ + (it->text.starts_with('~') ? " (--unset " + it->text.substr(1) : " (--set " + it->text) + ")";
      }
    }
    return source_;
  }

  [[noreturn]] void fail(std::initializer_list<std::string_view> keys, const std::string& message) const {
    throw InputError(one_line(where(keys) + ": " + message));
  }
  [[noreturn]] void fail_here(const std::string& message) const {
    throw InputError(one_line(source_ + ": " + message));
  }

 private:
  std::string source_;
  std::vector<Override> overrides_;
};

// ----------------------------------------------------------------------------------------
// Ranges

struct Range {
  enum Bound { none, open, closed };
  Bound lower = none, upper = none;
  double lo = 0.0, hi = 0.0;

  static Range gt(double v) { return {open, none, v, 0.0}; }
  static Range ge(double v) { return {closed, none, v, 0.0}; }
  static Range cc(double a, double b) { return {closed, closed, a, b}; }  ///< [a, b]
  static Range oc(double a, double b) { return {open, closed, a, b}; }    ///< (a, b]
  static Range co(double a, double b) { return {closed, open, a, b}; }    ///< [a, b)
  static Range oo(double a, double b) { return {open, open, a, b}; }      ///< (a, b)
  static Range finite() { return {none, none, 0.0, 0.0}; }                 ///< any finite number

  bool contains(double v) const {
    if (!std::isfinite(v)) return false;
    if (lower == open && !(v > lo)) return false;
    if (lower == closed && !(v >= lo)) return false;
    if (upper == open && !(v < hi)) return false;
    if (upper == closed && !(v <= hi)) return false;
    return true;
  }
  std::string text() const {
    if (upper == none && lower == none) return "a finite number";
    if (upper == none) return (lower == open ? "> " : ">= ") + format_double(lo);
    if (lower == none) return (upper == open ? "< " : "<= ") + format_double(hi);
    return std::string("in ") + (lower == open ? "(" : "[") + format_double(lo) + ", " + format_double(hi) +
           (upper == open ? ")" : "]");
  }
};

// ----------------------------------------------------------------------------------------
// Reading one table

class Reader {
 public:
  Reader(const Context& ctx, const toml::table* table, std::string path)
      : ctx_(ctx), table_(table), path_(std::move(path)) {}

  const Context& context() const { return ctx_; }
  std::string key(std::string_view name) const { return dotted(path_, name); }
  const toml::node* node(std::string_view name) const { return table_ ? table_->get(name) : nullptr; }
  bool has(std::string_view name) const { return node(name) != nullptr; }
  /// "key = value" as written.
  std::string assignment(std::string_view name) const { return key(name) + " = " + show(*node(name)); }

  [[noreturn]] void fail(std::string_view name, const std::string& message) const {
    const std::string k = key(name);
    ctx_.fail({k}, message);
  }
  /// The same, naming every key involved so that a --set touching any of them is shown.
  [[noreturn]] void fail(std::initializer_list<std::string_view> names, const std::string& message) const {
    std::vector<std::string> keys;
    for (auto n : names) keys.push_back(n.find('.') == std::string_view::npos ? key(n) : std::string(n));
    switch (keys.size()) {
      case 1: ctx_.fail({keys[0]}, message);
      case 2: ctx_.fail({keys[0], keys[1]}, message);
      default: ctx_.fail({keys[0], keys[1], keys[2]}, message);
    }
  }
  [[noreturn]] void wrong_type(std::string_view name, std::string_view expected) const {
    fail(name, assignment(name) + " has the wrong type: expected " + std::string(expected));
  }
  [[noreturn]] void out_of_range(std::string_view name, const std::string& allowed) const {
    const auto* f = node(name)->as_floating_point();
    const bool finite = !f || std::isfinite(f->get());
    fail(name, assignment(name) + (finite ? " is out of range: allowed " : " is not a finite number: allowed ") +
                   allowed);
  }

  /// A number (integers accepted), type-checked only.
  std::optional<double> number(std::string_view name) const {
    const toml::node* n = node(name);
    if (!n) return std::nullopt;
    if (const auto* i = n->as_integer()) return static_cast<double>(i->get());
    if (const auto* f = n->as_floating_point()) return f->get();
    wrong_type(name, "a number");
  }
  /// A number in `range`, or `fallback` when absent.
  double number(std::string_view name, double fallback, const Range& range) const {
    const auto v = number(name);
    if (!v) return fallback;
    if (!range.contains(*v)) out_of_range(name, range.text());
    return *v;
  }
  std::optional<std::int64_t> integer(std::string_view name) const {
    const toml::node* n = node(name);
    if (!n) return std::nullopt;
    if (const auto* i = n->as_integer()) return i->get();
    wrong_type(name, "an integer");
  }
  std::optional<std::string> string(std::string_view name) const {
    const toml::node* n = node(name);
    if (!n) return std::nullopt;
    if (const auto* s = n->as_string()) return s->get();
    wrong_type(name, "a string");
  }
  bool boolean(std::string_view name, bool fallback) const {
    const toml::node* n = node(name);
    if (!n) return fallback;
    if (const auto* b = n->as_boolean()) return b->get();
    wrong_type(name, "a boolean (true or false)");
  }
  /// An array of numbers (integers accepted), or nothing when absent.
  std::optional<std::vector<double>> numbers(std::string_view name) const {
    const toml::node* n = node(name);
    if (!n) return std::nullopt;
    return number_array(name, n->as_array(), "an array of numbers");
  }
  /// An array of arrays of numbers (a table's rows), or nothing when absent.
  std::optional<std::vector<std::vector<double>>> number_rows(std::string_view name) const {
    const toml::node* n = node(name);
    if (!n) return std::nullopt;
    const char* expected = "an array of arrays of numbers";
    const auto* a = n->as_array();
    if (!a) wrong_type(name, expected);
    std::vector<std::vector<double>> out;
    for (const auto& row : *a) out.push_back(number_array(name, row.as_array(), expected));
    return out;
  }
  /// One of `allowed` (a string), or `fallback` when absent.
  std::string choice(std::string_view name, std::string_view what, const std::vector<std::string>& allowed,
                     std::string fallback) const {
    const auto v = string(name);
    if (!v) return fallback;
    if (std::find(allowed.begin(), allowed.end(), *v) == allowed.end())
      fail(name, assignment(name) + " is not a known " + std::string(what) + ": allowed " + join(allowed));
    return *v;
  }
  /// A sub-table; absent gives a reader of nothing.
  Reader table(std::string_view name) const {
    const toml::node* n = node(name);
    if (n && !n->is_table()) wrong_type(name, "a table");
    return Reader(ctx_, n ? n->as_table() : nullptr, key(name));
  }

 private:
  /// The numbers of `a` (integers accepted); the key's wrong type when `a` is not an array of them.
  std::vector<double> number_array(std::string_view name, const toml::array* a, const char* expected) const {
    if (!a) wrong_type(name, expected);
    std::vector<double> out;
    for (const auto& e : *a) {
      if (const auto* i = e.as_integer()) out.push_back(static_cast<double>(i->get()));
      else if (const auto* f = e.as_floating_point()) out.push_back(f->get());
      else wrong_type(name, expected);
    }
    return out;
  }

  const Context& ctx_;
  const toml::table* table_;
  std::string path_;
};

// ----------------------------------------------------------------------------------------
// Unknown keys

struct Unknown {
  std::uint32_t line, column;  ///< 0: set by --set
  std::string full, message;
};

void find_unknown(const toml::table& table, const TableSchema& s, std::vector<Unknown>& found) {
  for (const auto& [k, v] : table) {
    const std::string name(k.str());
    const std::string full = dotted(s.path, name);
    const bool is_key = std::find(s.keys.begin(), s.keys.end(), name) != s.keys.end();
    const bool is_table = std::find(s.tables.begin(), s.tables.end(), name) != s.tables.end();
    if (is_table) {
      if (const auto* t = v.as_table()) find_unknown(*t, *schema_of(full), found);
      continue;  // not a table: a wrong type, reported when read
    }
    if (is_key) continue;

    const bool looks_table = v.is_table();
    const auto& same = looks_table ? s.tables : s.keys;
    const auto& other = looks_table ? s.keys : s.tables;
    auto suggestion = closest(name, same);
    if (!suggestion) suggestion = closest(name, other);
    std::string message;
    const std::string kind = looks_table ? "table" : "key";
    if (auto moved = moved_key(full)) {
      message = full + " is not a known key (did you mean " + *moved + "?)";
    } else if (suggestion) {
      message = full + " is not a known " + kind + " (did you mean " + dotted(s.path, *suggestion) + "?)";
    } else if (s.path.empty()) {
      message = full + " is not a known " + kind + ": allowed top-level keys " + join(s.keys) +
                " and tables " + join(s.tables);
    } else {
      std::vector<std::string> all = s.keys;
      all.insert(all.end(), s.tables.begin(), s.tables.end());
      message = full + " is not a known " + kind + ": allowed in [" + s.path + "] " + join(all);
    }
    const auto& b = k.source().begin;
    found.push_back({b.line, b.column, full, message});
  }
}

void check_unknown_keys(const toml::table& root, const Context& ctx) {
  std::vector<Unknown> found;
  find_unknown(root, *schema_of(""), found);
  if (found.empty()) return;
  // The first in the file; keys that only --set created come last.
  const auto order = [](const Unknown& u) {
    return std::pair(u.line == 0 ? std::numeric_limits<std::uint32_t>::max() : u.line, u.column);
  };
  const auto first = std::min_element(found.begin(), found.end(),
                                      [&](const Unknown& a, const Unknown& b) { return order(a) < order(b); });
  ctx.fail({first->full}, first->message);
}

// ----------------------------------------------------------------------------------------
// Overrides

/// Splits a dotted key into its parts; `malformed` reports an empty part.
template <class Fail>
std::vector<std::string> key_parts(const std::string& key, const Fail& malformed) {
  std::vector<std::string> parts;
  for (std::size_t start = 0;;) {
    const auto dot = key.find('.', start);
    parts.push_back(trim(std::string_view(key).substr(start, dot == std::string::npos ? dot : dot - start)));
    if (parts.back().empty()) malformed("empty part in the key " + quote(key));
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  return parts;
}

/// "~section.key" removes a key (or a whole table) from the scene, as if the file did not
/// have it; removing what is not there is harmless.
void apply_removal(toml::table& root, const std::string& text, Context& ctx) {
  const std::string key = trim(std::string_view(text).substr(1));
  const auto malformed = [&](const std::string& why) {
    ctx.fail_here("--unset " + quote(key) + " is malformed (" + why + "): expected section.key, e.g. friction.mu");
  };
  if (key.empty() || key.find('=') != std::string::npos) malformed("expected a key alone");
  const std::vector<std::string> parts = key_parts(key, malformed);
  ctx.add_override(join(parts, "."), "~" + key);
  toml::table* t = &root;
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    toml::node* n = t->get(parts[i]);
    if (!n || !n->is_table()) return;
    t = n->as_table();
  }
  t->erase(parts.back());
}

void apply_override(toml::table& root, const std::string& text, Context& ctx) {
  if (!text.empty() && text[0] == '~') return apply_removal(root, text, ctx);
  const auto eq = text.find('=');
  const auto malformed = [&](const std::string& why) {
    ctx.fail_here("--set " + quote(text) + " is malformed (" + why +
                  "): expected section.key=value, e.g. run.strain=20");
  };
  if (eq == std::string::npos) malformed("no '='");
  const std::string key = trim(std::string_view(text).substr(0, eq));
  const std::string value = trim(std::string_view(text).substr(eq + 1));
  if (key.empty()) malformed("no key before '='");

  const std::vector<std::string> parts = key_parts(key, malformed);
  std::string joined = join(parts, ".");
  ctx.add_override(joined, text);

  // The value in TOML syntax; anything else is taken as a bare string.
  toml::table parsed;
  bool is_toml = false;
  try {
    parsed = toml::parse("x = " + value);
    is_toml = parsed.size() == 1 && parsed.contains("x");
  } catch (const toml::parse_error&) {
    is_toml = false;
  }

  toml::table* t = &root;
  std::string path;
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    path = dotted(path, parts[i]);
    toml::node* n = t->get(parts[i]);
    if (!n) n = &t->insert(parts[i], toml::table{}).first->second;
    if (!n->is_table())
      ctx.fail({joined}, path + " = " + show(*n) + " is not a table: cannot set " + joined);
    t = n->as_table();
  }
  if (is_toml)
    t->insert_or_assign(parts.back(), std::move(*parsed.get("x")));
  else
    t->insert_or_assign(parts.back(), value);
}

// ----------------------------------------------------------------------------------------
// The sections

void apply_preset(Scene& s) {
  if (s.preset == "paper") {
    s.cell.lx_d = s.cell.ly_d = s.cell.height_d = 20.0;
    s.run.strain = 45.0;
  }
  // quick: the defaults of the structs.
}

void read_top(const Reader& top, Scene& s) {
  s.preset = top.choice("preset", "preset", {"quick", "paper"}, "");
  apply_preset(s);
  if (auto seed = top.integer("seed")) {
    if (*seed < 0) top.out_of_range("seed", ">= 0");
    s.seed = static_cast<std::uint64_t>(*seed);
  }
  if (auto threads = top.integer("threads")) {
    if (*threads < 0) top.out_of_range("threads", ">= 0 (0: all cores)");
    if (*threads > std::numeric_limits<int>::max())
      top.out_of_range("threads", "in [0, " + std::to_string(std::numeric_limits<int>::max()) + "]");
    s.threads = static_cast<int>(*threads);
  }
}

void read_grains(const Reader& r, Scene& s) {
  auto& g = s.grains;
  g.diameter = r.number("diameter", g.diameter, Range::gt(0));
  g.polydispersity = r.number("polydispersity", g.polydispersity, Range::cc(0, 0.5));
  g.density = r.number("density", g.density, Range::gt(0));
}

void read_material(const Reader& r, Scene& s) {
  auto& m = s.material;
  m.youngs_modulus = r.number("youngs_modulus", m.youngs_modulus, Range::gt(0));
  m.poisson_ratio = r.number("poisson_ratio", m.poisson_ratio, Range::oo(-1, 0.5));
  m.restitution = r.number("restitution", m.restitution, Range::oc(0, 1));
  m.tangential_damping_ratio = r.number("tangential_damping_ratio", m.tangential_damping_ratio, Range::ge(0));
  m.density = s.grains.density;
}

/// drive.mode = "..." as a phrase for messages ("(the default)" when not written).
std::string mode_phrase(const Reader& r, const Scene& s) {
  const std::string mode = s.drive.mode == DriveMode::volume ? "volume" : "pressure";
  return "drive.mode = " + quote(mode) + (r.has("mode") ? "" : " (the default)");
}

void read_servo(const Reader& r, Scene& s) {
  auto& v = s.servo;
  const std::string integrator = r.choice("integrator", "servo integrator", {"bdf", "adams", "explicit"}, "bdf");
  v.integrator = integrator == "adams"      ? ServoIntegrator::adams
                 : integrator == "explicit" ? ServoIntegrator::explicit_verlet
                                            : ServoIntegrator::bdf;
  v.mass_ratio = r.number("mass_ratio", v.mass_ratio, Range::gt(0));
  v.damping_ratio = r.number("damping_ratio", v.damping_ratio, Range::ge(0));
  v.layer_stiffness = r.boolean("layer_stiffness", v.layer_stiffness);
  v.relative_tolerance = r.number("relative_tolerance", v.relative_tolerance, Range::oc(0, 1e-2));
}

void read_drive(const Reader& r, Scene& s) {
  auto& d = s.drive;
  const std::string mode = r.choice("mode", "drive mode", {"pressure", "volume"}, "pressure");
  d.mode = mode == "volume" ? DriveMode::volume : DriveMode::pressure;
  const bool volume = d.mode == DriveMode::volume;
  const std::string mode_text = mode_phrase(r, s);

  if (volume) {
    if (r.has("pressure"))
      r.fail({"pressure", "mode"}, r.assignment("pressure") + " contradicts " + mode_text +
                             ": the pressure is imposed only in pressure mode (in volume mode it is measured)");
    if (r.has("inertial_number"))
      r.fail({"inertial_number", "mode"}, r.assignment("inertial_number") + " contradicts " + mode_text +
                                    ": allowed in volume mode drive.top_velocity or drive.shear_rate");
    if (r.has("servo") && !r.has("shear_stress"))
      r.fail({"servo", "mode"}, "[drive.servo] contradicts " + mode_text +
                          ": the top plate does not move vertically in volume mode (pressure mode, or "
                          "drive.shear_stress for the plate's horizontal motion)");
    d.volume_fraction = r.number("volume_fraction", d.volume_fraction, Range::co(0.3, 0.63));
  } else {
    if (r.has("volume_fraction"))
      r.fail({"volume_fraction", "mode"}, r.assignment("volume_fraction") + " contradicts " + mode_text +
                                    ": the volume fraction is imposed only with drive.mode = \"volume\"");
    d.pressure = r.number("pressure", d.pressure, Range::gt(0));
  }

  const std::vector<std::pair<std::string, RateControl>> rates = {
      {"top_velocity", RateControl::top_velocity},
      {"inertial_number", RateControl::inertial_number},
      {"shear_rate", RateControl::shear_rate},
      {"shear_stress", RateControl::shear_stress}};
  std::vector<std::pair<std::string, RateControl>> given;
  for (const auto& rate : rates)
    if (r.has(rate.first)) given.push_back(rate);
  if (given.size() > 1) {
    const std::string a = r.key(given[0].first), b = r.key(given[1].first);
    r.fail({given[0].first, given[1].first}, a + " and " + b + " both set the shear rate: give only one");
  }
  if (given.empty()) {
    if (volume)
      r.fail("mode", mode_text + " needs a shear rate: give drive.top_velocity, drive.shear_rate or drive.shear_stress");
    d.rate = RateControl::inertial_number;
    d.rate_value = 0.1;
  } else {
    d.rate = given[0].second;
    const auto v = r.number(given[0].first);
    if (!Range::gt(0).contains(*v)) r.out_of_range(given[0].first, "> 0");
    d.rate_value = *v;
  }
  // Imposed shear stress: the plate's speed is servoed; it starts from a given shear rate.
  if (d.stress_imposed()) {
    if (!r.has("initial_shear_rate"))
      r.fail("shear_stress", r.assignment("shear_stress") + " needs drive.initial_shear_rate [1/s], the rate of the "
                             "starting linear profile (and of the sample interval); the plate's speed then follows its ODE");
    d.initial_shear_rate = r.number("initial_shear_rate", 0.0, Range::gt(0));
  } else if (r.has("initial_shear_rate")) {
    r.fail("initial_shear_rate", r.assignment("initial_shear_rate") + " is used only with drive.shear_stress "
                                 "(an imposed rate needs no starting rate)");
  }

  if (!volume || d.stress_imposed()) read_servo(r.table("servo"), s);
  if (volume && r.table("servo").has("damping_ratio"))
    r.fail("servo", "drive.servo.damping_ratio damps the plate's vertical motion, which is fixed with " + mode_text +
                    "; allowed under imposed volume: integrator, mass_ratio, layer_stiffness, relative_tolerance");
}

/// friction.law = "table2d": mu_p at table_forces [N] x table_speeds [m/s], one row per force.
void read_table2d(const Reader& r, Scene& s) {
  auto& f = s.friction;
  const auto forces = r.numbers("table_forces"), speeds = r.numbers("table_speeds");
  const auto rows = r.number_rows("table_mu");
  if (!forces || !speeds || !rows)
    r.fail("law", "friction.law = \"table2d\" needs friction.table_forces [N], friction.table_speeds [m/s] and "
                  "friction.table_mu (one row of mu_p per force, one entry per speed)");
  f.table2d = {*forces, *speeds, *rows};
  try {
    contact::Table2DFriction check(f.table2d.forces, f.table2d.speeds, f.table2d.mu);
  } catch (const InputError& e) {
    r.fail("law", std::string("friction.law = \"table2d\": ") + e.what());
  }
}

/// The sliding-speed dependence of the friction (contact/speed_friction.hpp), any force law.
void read_speed_law(const Reader& r, Scene& s) {
  auto& v = s.friction.speed;
  v.law = r.choice("speed_law", "friction speed law", {"none", "log", "table"}, "none");
  const std::string law_text = "friction.speed_law = " + quote(v.law) + (r.has("speed_law") ? "" : " (the default)");
  std::vector<std::string> allowed = {"speed_law"};
  if (v.active()) allowed.insert(allowed.end(), {"speed_combine", "speed_max"});
  if (v.law == "log") allowed.insert(allowed.end(), {"speed_a", "speed_v0"});
  if (v.law == "table") allowed.insert(allowed.end(), {"speed_table_v", "speed_table_value"});
  for (const char* k : {"speed_combine", "speed_a", "speed_v0", "speed_table_v", "speed_table_value", "speed_max"})
    if (r.has(k) && std::find(allowed.begin(), allowed.end(), k) == allowed.end())
      r.fail({k, "speed_law"}, r.assignment(k) + " contradicts " + law_text + ": allowed with it only " + join(allowed));
  if (!v.active()) return;
  if (s.friction.law == "none")
    r.fail({"speed_law", "law"}, r.assignment("speed_law") + " contradicts friction.law = \"none\": there is no friction to modulate");
  const bool product = r.choice("speed_combine", "friction speed combination", {"product", "sum"}, "product") == "product";
  v.combination = product ? contact::SpeedCombination::product : contact::SpeedCombination::sum;
  v.max = r.number("speed_max", v.max, Range::gt(0));
  if (v.law == "log") {
    if (!r.has("speed_a") || !r.has("speed_v0"))
      r.fail("speed_law", law_text + " needs friction.speed_a [-] and friction.speed_v0 [m/s]: mu_p = f(Fn) (1 + a ln(1 + v/v0)) "
                                     "(speed_combine = \"product\") or f(Fn) + a ln(1 + v/v0) (\"sum\")");
    v.a = r.number("speed_a", 0.0, Range::finite());
    v.v0 = r.number("speed_v0", 0.0, Range::gt(0));
  } else {
    const auto speeds = r.numbers("speed_table_v"), values = r.numbers("speed_table_value");
    if (!speeds || !values)
      r.fail("speed_law", law_text + " needs friction.speed_table_v [m/s] and friction.speed_table_value [-] (arrays of "
                                     "equal length, speeds strictly increasing from >= 0)");
    v.table_v = *speeds;
    v.table_value = *values;
  }
  // Tabulated here as for the run, so that a bad table or a factor below 0 is refused now.
  contact::SpeedTable table;
  try {
    table = contact::make_speed_table(v);
  } catch (const InputError& e) {
    r.fail("speed_law", law_text + ": " + e.what());
  }
  if (product && table.min_value() < 0.0)
      r.fail({"speed_law", "speed_combine"}, law_text + " with speed_combine = \"product\" makes the speed factor " +
                                                 format_double(table.min_value()) + " somewhere up to friction.speed_max = " +
                                                 format_double(v.max) + " m/s: allowed a factor >= 0 (mu_p >= 0)");
}

void read_friction(const Reader& r, Scene& s) {
  auto& f = s.friction;
  f.law = r.choice("law", "friction law", {"none", "coulomb", "tanh", "step", "table2d"}, "coulomb");
  const std::string law_text = "friction.law = " + quote(f.law) + (r.has("law") ? "" : " (the default)");

  std::vector<std::string> allowed = {"law"};
  if (f.law == "coulomb") allowed.push_back("mu");
  if (f.law == "tanh" || f.law == "step")
    allowed.insert(allowed.end(), {"mu1", "mu2", "critical_force", "critical_force_pd2", "critical_force_ed2"});
  if (f.law == "tanh") allowed.push_back("transition_width_ratio");
  if (f.law == "table2d") allowed.insert(allowed.end(), {"table_forces", "table_speeds", "table_mu"});
  else if (f.law != "none")  // any force law times or plus a speed law (the table has its own speeds)
    allowed.insert(allowed.end(), {"speed_law", "speed_combine", "speed_a", "speed_v0", "speed_table_v",
                                   "speed_table_value", "speed_max"});
  else
    allowed.push_back("speed_law");  // read_speed_law names the contradiction
  for (const auto& k : schema_of("friction")->keys) {
    if (!r.has(k) || std::find(allowed.begin(), allowed.end(), k) != allowed.end()) continue;
    r.fail({k, "law"}, r.assignment(k) + " contradicts " + law_text + ": allowed with " + f.law + " only " +
                  join(allowed));
  }

  if (f.law == "table2d") return read_table2d(r, s);
  read_speed_law(r, s);
  if (f.law == "coulomb") f.mu = r.number("mu", f.mu, Range::ge(0));
  if (f.law != "tanh" && f.law != "step") return;

  f.mu1 = r.number("mu1", f.mu1, Range::ge(0));
  f.mu2 = r.number("mu2", f.mu2, Range::ge(0));
  if (f.law == "tanh")
    f.transition_width_ratio = r.number("transition_width_ratio", f.transition_width_ratio, Range::gt(0));

  const std::vector<std::string> forces = {"critical_force", "critical_force_pd2", "critical_force_ed2"};
  std::vector<std::string> given;
  for (const auto& k : forces)
    if (r.has(k)) given.push_back(k);
  if (given.empty())
    r.fail("law", law_text + " needs the critical force F*: give exactly one of friction.critical_force [N], "
                             "friction.critical_force_pd2 (F*/(P d^2)) or friction.critical_force_ed2 (F*/(E d^2))");
  if (given.size() > 1)
    r.fail({given[0], given[1]}, r.key(given[0]) + " and " + r.key(given[1]) + " both set the critical force: give only one");
  const std::string& k = given[0];
  if (k == "critical_force_pd2" && s.drive.mode == DriveMode::volume)
    r.fail({k, "drive.mode"}, r.assignment(k) + " contradicts drive.mode = \"volume\": F*/(P d^2) needs an imposed pressure; "
                                "allowed in volume mode friction.critical_force or friction.critical_force_ed2");
  const double value = r.number(k, 0.0, Range::gt(0));
  if (value <= 0.0) r.out_of_range(k, "> 0");  // absent is impossible here
  const double d2 = s.grains.diameter * s.grains.diameter;
  f.critical_force_pd2 = f.critical_force_ed2 = 0.0;
  if (k == "critical_force") {
    f.critical_force = value;
  } else if (k == "critical_force_pd2") {
    f.critical_force_pd2 = value;
    f.critical_force = value * s.drive.pressure * d2;
  } else {
    f.critical_force_ed2 = value;
    f.critical_force = value * s.material.youngs_modulus * d2;
  }
}

void read_cell(const Reader& r, Scene& s) {
  auto& c = s.cell;
  c.lx_d = r.number("lx_d", c.lx_d, Range::ge(3));
  c.ly_d = r.number("ly_d", c.ly_d, Range::ge(3));
  c.height_d = r.number("height_d", c.height_d, Range::ge(4));
  c.plate_thickness_d = r.number("plate_thickness_d", c.plate_thickness_d, Range::cc(0.5, 5));
  if (s.drive.mode == DriveMode::volume && r.has("packing_fraction"))
    r.fail({"packing_fraction", "drive.mode"}, r.assignment("packing_fraction") +
                                   " contradicts drive.mode = \"volume\": the packing is made at "
                                   "drive.volume_fraction; allowed only in pressure mode");
  c.packing_fraction = r.number("packing_fraction", c.packing_fraction, Range::cc(0.3, 0.62));
  if (r.has("packing_overlap_d")) c.packing_overlap_d = r.number("packing_overlap_d", 0.0, Range::cc(1e-12, 0.1));
  c.lees_edwards = r.choice("boundary", "cell boundary", {"plates", "lees_edwards"}, "plates") == "lees_edwards";
}

void read_time(const Reader& r, Scene& s) {
  auto& t = s.time;
  if (r.has("dt_fraction") && r.has("time_step"))
    r.fail({"dt_fraction", "time_step"}, "time.dt_fraction and time.time_step both set the time step: give only one");
  t.dt_fraction = r.number("dt_fraction", t.dt_fraction, Range::oc(0, 0.5));
  t.time_step = r.number("time_step", t.time_step, Range::gt(0));
  t.skin_d = r.number("skin_d", t.skin_d, Range::oc(0, 1));
}

void read_run(const Reader& r, Scene& s) {
  auto& u = s.run;
  u.strain = r.number("strain", u.strain, Range::gt(0));

  if (const toml::node* n = r.node("transient_strain")) {
    if (const auto* str = n->as_string()) {
      if (str->get() != "auto")
        r.fail("transient_strain", r.assignment("transient_strain") +
                                       " is not allowed: allowed a number >= 0 and < run.strain, or \"auto\"");
      u.transient_strain = -1.0;
    } else if (n->is_number()) {
      const double v = *r.number("transient_strain");
      if (!(Range::ge(0).contains(v) && v < u.strain))
        r.out_of_range("transient_strain", ">= 0 and < run.strain = " + format_double(u.strain) + ", or \"auto\"");
      u.transient_strain = v;
    } else {
      r.wrong_type("transient_strain", "a number or \"auto\"");
    }
  }

  u.target_relative_error = r.number("target_relative_error", u.target_relative_error, Range::ge(0));
  const double max_sample = u.strain / 20.0;
  if (auto v = r.number("sample_strain")) {
    if (!(Range::gt(0).contains(*v) && *v <= max_sample))
      r.out_of_range("sample_strain", "> 0 and <= run.strain / 20 = " + format_double(max_sample));
    u.sample_strain = *v;
  } else if (u.sample_strain > max_sample) {
    r.context().fail({"run.sample_strain", "run.strain"},
                     "run.sample_strain = " + format_double(u.sample_strain) +
                         " (the default) is out of range for run.strain = " + format_double(u.strain) +
                         ": allowed > 0 and <= run.strain / 20 = " + format_double(max_sample) +
                         "; give run.sample_strain");
  }

  // Central region: what is left between the plates must be more than a grain thick.
  const double max_exclusion = (s.cell.height_d - 1.0) / 2.0;
  const std::string exclusion_text =
      ">= 0 and < (cell.height_d - 1) / 2 = " + format_double(max_exclusion);
  if (auto v = r.number("central_exclusion_d")) {
    if (!(Range::ge(0).contains(*v) && *v < max_exclusion)) r.out_of_range("central_exclusion_d", exclusion_text);
    u.central_exclusion_d = *v;
  } else if (!(u.central_exclusion_d < max_exclusion)) {
    r.context().fail({"run.central_exclusion_d", "cell.height_d"}, "run.central_exclusion_d = " + format_double(u.central_exclusion_d) +
                                      " (the default) is out of range for cell.height_d = " +
                                      format_double(s.cell.height_d) + ": allowed " + exclusion_text +
                                      "; give run.central_exclusion_d");
  }
  u.profile_bin_d = r.number("profile_bin_d", u.profile_bin_d, Range::gt(0));
  u.progress_seconds = r.number("progress_seconds", u.progress_seconds, Range::ge(0));
  if (auto from = r.string("start_from")) u.start_from = *from;
  if (!u.start_from.empty() && s.cell.lees_edwards)
    r.fail({"start_from", "cell.boundary"}, r.assignment("start_from") + " is not offered with cell.boundary = "
                                            "\"lees_edwards\": a restart carries the plates' state only");
}

void read_engine(const Reader& r, Scene& s) {
  auto& e = s.engine;
  const std::string kind = r.choice("kind", "engine", {"soft", "rigid", "auto"}, "soft");
  e.kind = kind == "rigid" ? EngineKind::rigid : kind == "auto" ? EngineKind::automatic : EngineKind::soft;
  contact::WaltonOptions& w = e.collision;
  w.tangential_restitution = r.number("tangential_restitution", w.tangential_restitution, Range::cc(-1, 1));
  w.tc_model = r.boolean("tc_model", w.tc_model);
  w.tc_keeps_friction = r.boolean("tc_friction", w.tc_keeps_friction);
  w.tc_smooth_fraction = r.number("tc_smooth_below", w.tc_smooth_fraction, Range::cc(0, 1));
  w.soft_coulomb_budget = r.choice("sliding_impulse", "engine sliding impulse", {"soft", "walton"}, "soft") == "soft";
  e.auto_rigid_below = r.number("auto_rigid_below", e.auto_rigid_below, Range::ge(0));
  // auto may pick the rigid engine, whose grains start apart (the packing is built before the choice).
  if (e.kind == EngineKind::automatic && s.cell.packing_overlap_d > 1e-8)
    r.fail({"kind", "cell.packing_overlap_d"},
           "cell.packing_overlap_d = " + format_double(s.cell.packing_overlap_d) +
               " is out of range with engine.kind = \"auto\": allowed <= 1e-8 (hard spheres must start apart)");
  if (s.drive.stress_imposed() && s.cell.lees_edwards)
    r.fail({"drive.shear_stress", "cell.boundary"}, "drive.shear_stress needs cell.boundary = \"plates\": the "
                                                   "stress is imposed on the top plate");
}

void read_output(const Reader& r, Scene& s) {
  auto& o = s.output;
  if (auto file = r.string("file")) {
    if (file->empty()) r.fail("file", "output.file = \"\" is out of range: allowed a non-empty file name");
    o.file = *file;
  }
  o.snapshot_strain = r.number("snapshot_strain", o.snapshot_strain, Range::ge(0));
  o.snapshot_contacts = r.boolean("snapshot_contacts", o.snapshot_contacts);
  o.checkpoint_minutes = r.number("checkpoint_minutes", o.checkpoint_minutes, Range::ge(0));
}

}  // namespace

Scene parse_scene(std::string_view text, std::string_view source, const std::vector<std::string>& overrides) {
  Context ctx{std::string(source)};
  toml::table root;
  try {
    root = toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    const auto& b = e.source().begin;
    throw InputError(one_line(std::string(source) + ":" + std::to_string(b.line) + ":" + std::to_string(b.column) +
                              ": TOML syntax error: " + std::string(e.description())));
  }
  for (const auto& o : overrides) apply_override(root, o, ctx);
  check_unknown_keys(root, ctx);

  Scene s;
  s.source = std::string(source);
  const Reader top(ctx, &root, "");
  read_top(top, s);
  read_grains(top.table("grains"), s);
  read_material(top.table("material"), s);
  read_drive(top.table("drive"), s);
  read_friction(top.table("friction"), s);
  read_cell(top.table("cell"), s);
  read_time(top.table("time"), s);
  read_engine(top.table("engine"), s);
  read_run(top.table("run"), s);
  read_output(top.table("output"), s);
  // What the engine's capability row excludes is refused here, before anything runs.
  if (const auto refusal = engine_refusal(s, s.engine.kind)) {
    std::vector<std::string_view> keys(refusal->keys.begin(), refusal->keys.end());
    switch (keys.size()) {
      case 2: ctx.fail({keys[0], keys[1]}, refusal->message);
      default: ctx.fail({keys[0], keys[1], keys[2]}, refusal->message);
    }
  }
  return s;
}

Scene load_scene(const std::string& path, const std::vector<std::string>& overrides) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw InputError(path + ": cannot read the file (it is a directory)");
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) throw InputError(path + ": cannot read the file (" + std::strerror(errno) + ")");
  std::string text;
  char buf[65536];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) text.append(buf, n);
  const bool failed = std::ferror(f) != 0;
  const int err = errno;
  std::fclose(f);
  if (failed) throw InputError(path + ": cannot read the file (" + std::strerror(err) + ")");
  return parse_scene(text, path, overrides);
}

std::string scene_to_toml(const Scene& s) {
  std::ostringstream o;
  const auto num = [](double v) { return toml_double(v); };
  const auto yes = [](bool b) { return b ? "true" : "false"; };

  o << "# granrheo scene, resolved: every key written out (docs/scene.md)\n";
  if (!s.source.empty()) o << "# read from " << one_line(s.source) << "\n";
  o << "# preset = " << (s.preset.empty() ? "(none)" : quote(s.preset)) << " (expanded below)\n";
  o << "seed = " << s.seed << "\n";
  o << "threads = " << s.threads << "\n";

  o << "\n[grains]\n";
  o << "diameter = " << num(s.grains.diameter) << "  # [m]\n";
  o << "polydispersity = " << num(s.grains.polydispersity) << "\n";
  o << "density = " << num(s.grains.density) << "  # [kg/m^3], also the material's\n";

  o << "\n[material]\n";
  o << "youngs_modulus = " << num(s.material.youngs_modulus) << "  # [Pa]\n";
  o << "poisson_ratio = " << num(s.material.poisson_ratio) << "\n";
  o << "restitution = " << num(s.material.restitution) << "\n";
  o << "tangential_damping_ratio = " << num(s.material.tangential_damping_ratio) << "\n";

  const auto& f = s.friction;
  o << "\n[friction]\n";
  o << "law = " << quote(f.law) << "\n";
  if (f.law == "coulomb") o << "mu = " << num(f.mu) << "\n";
  if (f.law == "tanh" || f.law == "step") {
    o << "mu1 = " << num(f.mu1) << "\n";
    o << "mu2 = " << num(f.mu2) << "\n";
    o << "critical_force = " << num(f.critical_force) << "  # [N]";
    if (f.critical_force_pd2 > 0.0) o << ", from critical_force_pd2 = " << num(f.critical_force_pd2) << " (F*/(P d^2))";
    if (f.critical_force_ed2 > 0.0) o << ", from critical_force_ed2 = " << num(f.critical_force_ed2) << " (F*/(E d^2))";
    o << "\n";
    if (f.law == "tanh") o << "transition_width_ratio = " << num(f.transition_width_ratio) << "\n";
  }
  const auto list = [&](const std::vector<double>& v) {
    std::string t = "[";
    for (std::size_t k = 0; k < v.size(); ++k) t += (k ? ", " : "") + num(v[k]);
    return t + "]";
  };
  if (f.law == "table2d") {
    o << "table_forces = " << list(f.table2d.forces) << "  # [N]\n";
    o << "table_speeds = " << list(f.table2d.speeds) << "  # [m/s]\n";
    o << "table_mu = [";
    for (std::size_t k = 0; k < f.table2d.mu.size(); ++k) o << (k ? ", " : "") << list(f.table2d.mu[k]);
    o << "]  # one row per force\n";
  }
  if (const auto& v = f.speed; v.active()) {
    o << "speed_law = " << quote(v.law) << "\n";
    o << "speed_combine = " << (v.combination == contact::SpeedCombination::product ? "\"product\"" : "\"sum\"") << "\n";
    if (v.law == "log") o << "speed_a = " << num(v.a) << "\nspeed_v0 = " << num(v.v0) << "  # [m/s]\n";
    if (v.law == "table") {
      o << "speed_table_v = " << list(v.table_v) << "  # [m/s]\n";
      o << "speed_table_value = " << list(v.table_value) << "\n";
    }
    o << "speed_max = " << num(v.max) << "  # [m/s] tabulated up to here, constant beyond\n";
  }

  const bool volume = s.drive.mode == DriveMode::volume;
  o << "\n[cell]\n";
  o << "lx_d = " << num(s.cell.lx_d) << "\n";
  o << "ly_d = " << num(s.cell.ly_d) << "\n";
  o << "height_d = " << num(s.cell.height_d) << "\n";
  o << "plate_thickness_d = " << num(s.cell.plate_thickness_d) << "\n";
  o << "boundary = " << (s.cell.lees_edwards ? "\"lees_edwards\"" : "\"plates\"") << "\n";
  if (s.cell.packing_overlap_d > 0.0) o << "packing_overlap_d = " << num(s.cell.packing_overlap_d) << "\n";
  else o << "# packing_overlap_d: by engine (1e-3 soft, 1e-8 rigid)\n";
  if (!volume)
    o << "packing_fraction = " << num(s.cell.packing_fraction) << "\n";
  else
    o << "# packing_fraction: the packing is made at drive.volume_fraction\n";

  o << "\n[drive]\n";
  o << "mode = " << (volume ? "\"volume\"" : "\"pressure\"") << "\n";
  if (volume)
    o << "volume_fraction = " << num(s.drive.volume_fraction) << "\n";
  else
    o << "pressure = " << num(s.drive.pressure) << "  # [Pa]\n";
  switch (s.drive.rate) {
    case RateControl::top_velocity: o << "top_velocity = " << num(s.drive.rate_value) << "  # [m/s]\n"; break;
    case RateControl::inertial_number: o << "inertial_number = " << num(s.drive.rate_value) << "\n"; break;
    case RateControl::shear_rate: o << "shear_rate = " << num(s.drive.rate_value) << "  # [1/s]\n"; break;
    case RateControl::shear_stress:
      o << "shear_stress = " << num(s.drive.rate_value) << "  # [Pa]\n";
      o << "initial_shear_rate = " << num(s.drive.initial_shear_rate) << "  # [1/s]\n";
      break;
  }
  if (!volume || s.drive.stress_imposed()) {
    o << "\n[drive.servo]\n";
    const char* integrator = s.servo.integrator == ServoIntegrator::adams             ? "adams"
                             : s.servo.integrator == ServoIntegrator::explicit_verlet ? "explicit"
                                                                                      : "bdf";
    o << "integrator = " << quote(integrator) << "\n";
    o << "mass_ratio = " << num(s.servo.mass_ratio) << "\n";
    if (!volume) o << "damping_ratio = " << num(s.servo.damping_ratio) << "\n";
    o << "layer_stiffness = " << yes(s.servo.layer_stiffness) << "\n";
    o << "relative_tolerance = " << num(s.servo.relative_tolerance) << "\n";
  }

  o << "\n[time]\n";
  if (s.time.time_step > 0.0)
    o << "time_step = " << num(s.time.time_step) << "  # [s]\n";
  else
    o << "dt_fraction = " << num(s.time.dt_fraction) << "  # of the Rayleigh time\n";
  o << "skin_d = " << num(s.time.skin_d) << "\n";

  o << "\n[engine]\n";
  o << "kind = "
    << (s.engine.kind == EngineKind::rigid ? "\"rigid\"" : s.engine.kind == EngineKind::automatic ? "\"auto\"" : "\"soft\"")
    << "\n";
  o << "tangential_restitution = " << num(s.engine.collision.tangential_restitution) << "  # beta0, rigid engine\n";
  o << "tc_model = " << yes(s.engine.collision.tc_model) << "\n";
  o << "tc_friction = " << yes(s.engine.collision.tc_keeps_friction) << "\n";
  o << "tc_smooth_below = " << num(s.engine.collision.tc_smooth_fraction) << "  # of t_c\n";
  o << "sliding_impulse = " << (s.engine.collision.soft_coulomb_budget ? "\"soft\"" : "\"walton\"")
    << "  # mu_p kappa(e) J_n as the soft bound, or mu_p J_n\n";
  o << "auto_rigid_below = " << num(s.engine.auto_rigid_below) << "  # rho d^2 gamma_dot^2 / E; 0: the measured crossover\n";

  o << "\n[run]\n";
  o << "strain = " << num(s.run.strain) << "\n";
  if (s.run.transient_strain < 0.0)
    o << "transient_strain = \"auto\"\n";
  else
    o << "transient_strain = " << num(s.run.transient_strain) << "\n";
  o << "target_relative_error = " << num(s.run.target_relative_error) << "\n";
  o << "sample_strain = " << num(s.run.sample_strain) << "\n";
  o << "central_exclusion_d = " << num(s.run.central_exclusion_d) << "\n";
  o << "profile_bin_d = " << num(s.run.profile_bin_d) << "\n";
  o << "progress_seconds = " << num(s.run.progress_seconds) << "  # [s]\n";
  if (!s.run.start_from.empty()) o << "start_from = " << quote(s.run.start_from) << "\n";

  o << "\n[output]\n";
  o << "file = " << quote(s.output.file) << "\n";
  o << "snapshot_strain = " << num(s.output.snapshot_strain) << "\n";
  o << "snapshot_contacts = " << yes(s.output.snapshot_contacts) << "\n";
  o << "checkpoint_minutes = " << num(s.output.checkpoint_minutes) << "\n";
  return o.str();
}

}  // namespace granrheo::rheometer
