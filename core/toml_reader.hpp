#pragma once
// The generic TOML reader of granrheo's input files (scenes, sweeps, calibrations): one-line
// messages that name the file, the dotted key, the value and what is allowed; typed values
// with ranges; unknown keys with a did-you-mean; --set and --unset overrides. Every mistake is
// an InputError.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>
#include <toml++/toml.h>
#include <vector>

#include "core/errors.hpp"

namespace granrheo::core {

// ----------------------------------------------------------------------------------------
// Formatting

/// The text with line breaks made spaces.
std::string one_line(std::string s);
/// What a message says is allowed: its text after the last "allowed " ("" when none).
std::string allowed_in(std::string_view message);
/// Shortest text that reads back as the same double (1e7, 5e-4).
std::string format_double(double v);
/// A double as a TOML float literal (always with '.', 'e', "inf" or "nan").
std::string toml_double(double v);
/// A TOML basic string literal.
std::string quote(std::string_view s);
/// A node as it would be written in TOML, on one line; cut to about `limit` characters (0: whole).
std::string show(const toml::node& n, std::size_t limit = 80);
/// A node as a TOML literal on one line, whole (tables inline), as --set takes it; numbers
/// as std::to_chars writes them ("1e+07"), so that a sweep's point names stay as they were.
std::string toml_literal(const toml::node& n);
/// An array of numbers as a TOML array literal.
std::string toml_array(const std::vector<double>& values);
std::string join(const std::vector<std::string>& items, std::string_view sep = ", ");
std::string trim(std::string_view s);
/// "path.key", or "key" at the top level.
std::string dotted(std::string_view path, std::string_view key);
/// The closest candidate within max(2, len/3) edits (and fewer edits than the key has
/// characters, so that "ab" is not "mu"); ties go to the first candidate.
std::optional<std::string> closest(std::string_view key, const std::vector<std::string>& candidates);

// ----------------------------------------------------------------------------------------
// Messages

struct Override {
  std::string key;   ///< dotted key it sets
  std::string text;  ///< as given
};

/// The file being read and the overrides applied to it, for the messages.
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

  /// An InputError naming the first of `keys` apart, with the value as written and what is
  /// allowed (by default the message's text after its last "allowed ").
  [[noreturn]] void fail(std::initializer_list<std::string_view> keys, const std::string& message,
                         std::string value = {}, std::string allowed = {}) const {
    throw InputError(one_line(where(keys) + ": " + message), keys.size() ? std::string(*keys.begin()) : std::string(),
                     one_line(std::move(value)), one_line(allowed.empty() ? allowed_in(message) : allowed));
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

  [[noreturn]] void fail(std::string_view name, const std::string& message, const std::string& allowed = {}) const {
    const std::string k = key(name);
    ctx_.fail({k}, message, has(name) ? show(*node(name)) : std::string(), allowed);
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
    fail(name, assignment(name) + " has the wrong type: expected " + std::string(expected), std::string(expected));
  }
  [[noreturn]] void out_of_range(std::string_view name, const std::string& allowed) const {
    const auto* f = node(name)->as_floating_point();
    const bool finite = !f || std::isfinite(f->get());
    fail(name, assignment(name) + (finite ? " is out of range: allowed " : " is not a finite number: allowed ") +
                   allowed,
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
      fail(name, assignment(name) + " is not a known " + std::string(what) + ": allowed " + join(allowed), join(allowed));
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
// The keys a file may hold

/// One table of a file's schema: its value keys and sub-tables.
struct TableSchema {
  std::string path;                 ///< "" for the top level, else e.g. "drive.servo"
  std::vector<std::string> keys;    ///< values
  std::vector<std::string> tables;  ///< sub-tables
};

/// Refuses the first key (in file order; --set keys last) that `schema` does not hold, with
/// the closest known key, or `moved(full key)` when that names where the key lives.
void check_unknown_keys(const toml::table& root, const std::vector<TableSchema>& schema, const Context& ctx,
                        std::optional<std::string> (*moved)(std::string_view full) = nullptr);

// ----------------------------------------------------------------------------------------
// Parsing and overrides

/// Parses TOML text; a syntax error is an InputError naming source:line:column.
toml::table parse_toml(std::string_view text, std::string_view source);
/// The whole file at path; an InputError naming it when it cannot be read.
std::string read_text_file(const std::string& path);
/// Applies "section.key=value" (value in TOML syntax, a bare word taken as a string; an inline
/// table replaces the whole table) or "~section.key" (removes the key or table).
void apply_override(toml::table& root, const std::string& text, Context& ctx);

}  // namespace granrheo::core
