#include "core/toml_reader.hpp"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <sstream>
#include <utility>

namespace granrheo::core {

std::string one_line(std::string s) {
  for (char& c : s)
    if (c == '\n' || c == '\r') c = ' ';
  return s;
}

std::string allowed_in(std::string_view message) {
  const auto at = message.rfind("allowed ");
  return at == std::string_view::npos ? std::string() : std::string(message.substr(at + 8));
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
std::string show(const toml::node& n, std::size_t limit) {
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
        s += (first ? "" : ", ") + show(e, 0);
        first = false;
      }
      s += "]";
      break;
    }
    case toml::node_type::table: {
      s = "{";
      bool first = true;
      for (const auto& [k, v] : *n.as_table()) {
        s += (first ? " " : ", ") + std::string(k.str()) + " = " + show(v, 0);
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
  if (limit > 3 && s.size() > limit) s = s.substr(0, limit - 3) + "...";
  return one_line(s);
}

std::string join(const std::vector<std::string>& items, std::string_view sep) {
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

std::string dotted(std::string_view path, std::string_view key) {
  return path.empty() ? std::string(key) : std::string(path) + "." + std::string(key);
}


std::string toml_literal(const toml::node& n) {
  if (const auto* s = n.as_string()) return quote(s->get());
  if (const auto* i = n.as_integer()) return std::to_string(i->get());
  if (const auto* f = n.as_floating_point()) {
    char buf[64];
    auto [end, ec] = std::to_chars(buf, buf + sizeof buf, f->get());
    std::string text = ec == std::errc{} ? std::string(buf, end) : "nan";
    if (text.find_first_of(".eEn") == std::string::npos) text += ".0";
    return text;
  }
  if (const auto* b = n.as_boolean()) return b->get() ? "true" : "false";
  std::string out;
  if (const auto* a = n.as_array()) {
    for (const auto& e : *a) out += (out.empty() ? "" : ", ") + toml_literal(e);
    return "[" + out + "]";
  }
  if (const auto* t = n.as_table()) {
    for (const auto& [k, v] : *t) out += (out.empty() ? "" : ", ") + std::string(k.str()) + " = " + toml_literal(v);
    return "{" + out + "}";
  }
  return "\"(a date or time)\"";  // not a value of granrheo's files
}

std::string toml_array(const std::vector<double>& values) {
  std::string t = "[";
  for (std::size_t k = 0; k < values.size(); ++k) t += (k ? ", " : "") + toml_double(values[k]);
  return t + "]";
}

// ----------------------------------------------------------------------------------------
// Unknown keys

namespace {

struct Unknown {
  std::uint32_t line, column;  ///< 0: set by --set
  std::string full, message;
  std::string allowed;  ///< the suggestion, or the keys allowed there
};

using MovedKey = std::optional<std::string> (*)(std::string_view);

const TableSchema* schema_of(const std::vector<TableSchema>& schema, std::string_view path) {
  for (const auto& t : schema)
    if (t.path == path) return &t;
  return nullptr;
}

void find_unknown(const toml::table& table, const TableSchema& s, const std::vector<TableSchema>& schema, MovedKey moved_key,
                  std::vector<Unknown>& found) {
  for (const auto& [k, v] : table) {
    const std::string name(k.str());
    const std::string full = dotted(s.path, name);
    const bool is_key = std::find(s.keys.begin(), s.keys.end(), name) != s.keys.end();
    const bool is_table = std::find(s.tables.begin(), s.tables.end(), name) != s.tables.end();
    if (is_table) {
      if (const auto* t = v.as_table()) find_unknown(*t, *schema_of(schema, full), schema, moved_key, found);
      continue;  // not a table: a wrong type, reported when read
    }
    if (is_key) continue;

    const bool looks_table = v.is_table();
    const auto& same = looks_table ? s.tables : s.keys;
    const auto& other = looks_table ? s.keys : s.tables;
    auto suggestion = closest(name, same);
    if (!suggestion) suggestion = closest(name, other);
    std::string message, allowed;
    const std::string kind = looks_table ? "table" : "key";
    if (auto moved = moved_key ? moved_key(full) : std::nullopt) {
      allowed = *moved;
      message = full + " is not a known key (did you mean " + *moved + "?)";
    } else if (suggestion) {
      allowed = dotted(s.path, *suggestion);
      message = full + " is not a known " + kind + " (did you mean " + allowed + "?)";
    } else if (s.path.empty()) {
      allowed = "top-level keys " + join(s.keys) + " and tables " + join(s.tables);
      message = full + " is not a known " + kind + ": allowed " + allowed;
    } else {
      std::vector<std::string> all = s.keys;
      all.insert(all.end(), s.tables.begin(), s.tables.end());
      allowed = "in [" + s.path + "] " + join(all);
      message = full + " is not a known " + kind + ": allowed " + allowed;
    }
    const auto& b = k.source().begin;
    found.push_back({b.line, b.column, full, message, allowed});
  }
}

}  // namespace

void check_unknown_keys(const toml::table& root, const std::vector<TableSchema>& schema, const Context& ctx,
                        MovedKey moved) {
  std::vector<Unknown> found;
  find_unknown(root, *schema_of(schema, ""), schema, moved, found);
  if (found.empty()) return;
  // The first in the file; keys that only --set created come last.
  const auto order = [](const Unknown& u) {
    return std::pair(u.line == 0 ? std::numeric_limits<std::uint32_t>::max() : u.line, u.column);
  };
  const auto first = std::min_element(found.begin(), found.end(),
                                      [&](const Unknown& a, const Unknown& b) { return order(a) < order(b); });
  ctx.fail({first->full}, first->message, "", first->allowed);
}

namespace {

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

}  // namespace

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


toml::table parse_toml(std::string_view text, std::string_view source) {
  try {
    return toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    const auto& b = e.source().begin;
    throw InputError(one_line(std::string(source) + ":" + std::to_string(b.line) + ":" + std::to_string(b.column) +
                              ": TOML syntax error: " + std::string(e.description())));
  }
}

std::string read_text_file(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw InputError(path + ": cannot read the file (it is a directory)");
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
  return text;
}

}  // namespace granrheo::core
