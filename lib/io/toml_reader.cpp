#include "io/toml_reader.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/error.h"

namespace screwdem {
namespace {

std::string show(const toml::node& n) {
  std::ostringstream s;
  if (n.is_table()) s << "a table";
  else if (auto* a = n.as_array()) s << "an array of " << a->size();
  else n.visit([&s](auto&& v) { s << v; });
  return s.str();
}

}  // namespace

std::string Range::describe() const {
  std::ostringstream s;
  if (std::isinf(lo)) s << "(-inf";
  else s << (open_lo ? "(" : "[") << lo;
  s << ", ";
  if (std::isinf(hi)) s << "inf)";
  else s << hi << "]";
  return s.str();
}

TomlTable::TomlTable(toml::table& table, std::string file, std::string path)
    : table_(&table),
      file_(std::move(file)),
      path_(std::move(path)),
      used_(std::make_shared<std::vector<std::string>>()),
      asked_(std::make_shared<std::vector<std::string>>()) {}

std::string TomlTable::key_path(std::string_view key) const {
  return path_.empty() ? std::string(key) : path_ + "." + std::string(key);
}

int TomlTable::line_of(std::string_view key) const {
  const toml::node* n = get(key);
  if (n && n->source().begin.line > 0) return static_cast<int>(n->source().begin.line);
  return static_cast<int>(table_->source().begin.line);
}

void TomlTable::fail(std::string_view key, const std::string& what) const {
  std::ostringstream m;
  m << file_;
  const int line = line_of(key);
  if (line > 0) m << ":" << line;
  m << ": " << key_path(key) << ": " << what;
  throw Error(m.str());
}

const toml::node* TomlTable::get(std::string_view key) const { return table_->get(key); }

bool TomlTable::has(std::string_view key) const {
  asked_->emplace_back(key);
  return get(key) != nullptr;
}

bool TomlTable::given(std::string_view key) const {
  const toml::node* n = get(key);
  return n && n->source().begin.line > 0;
}

double TomlTable::number(std::string_view key, double fallback, Range range) {
  used_->emplace_back(key);
  if (!has(key)) {
    table_->insert_or_assign(key, fallback);
    return fallback;
  }
  return number(key, range);
}

double TomlTable::number(std::string_view key, Range range) {
  used_->emplace_back(key);
  const toml::node* n = get(key);
  if (!n) fail(key, "missing; expected a number in " + range.describe());
  if (!n->is_number()) fail(key, "expected a number, got " + show(*n));
  const double v = n->value<double>().value();
  if (!std::isfinite(v)) fail(key, "expected a finite number, got " + show(*n));
  if (!range.contains(v)) fail(key, "expected a number in " + range.describe() + ", got " + show(*n));
  return v;
}

std::int64_t TomlTable::integer(std::string_view key, std::int64_t fallback, std::int64_t lo,
                                std::int64_t hi) {
  used_->emplace_back(key);
  const toml::node* n = get(key);
  if (!n) {
    table_->insert_or_assign(key, fallback);
    return fallback;
  }
  if (!n->is_integer()) fail(key, "expected a whole number, got " + show(*n));
  const std::int64_t v = n->value<std::int64_t>().value();
  if (v < lo || v > hi)
    fail(key, "expected a whole number in [" + std::to_string(lo) + ", " + std::to_string(hi) +
                  "], got " + std::to_string(v));
  return v;
}

bool TomlTable::boolean(std::string_view key, bool fallback) {
  used_->emplace_back(key);
  const toml::node* n = get(key);
  if (!n) {
    table_->insert_or_assign(key, fallback);
    return fallback;
  }
  if (!n->is_boolean()) fail(key, "expected true or false, got " + show(*n));
  return n->value<bool>().value();
}

std::string TomlTable::text(std::string_view key, std::string_view fallback,
                            std::initializer_list<std::string_view> choices) {
  used_->emplace_back(key);
  if (!has(key)) {
    table_->insert_or_assign(key, std::string(fallback));
    return std::string(fallback);
  }
  return text(key, choices);
}

std::string TomlTable::text(std::string_view key, std::initializer_list<std::string_view> choices) {
  used_->emplace_back(key);
  const toml::node* n = get(key);
  if (!n) fail(key, "missing; expected a string");
  if (!n->is_string()) fail(key, "expected a string, got " + show(*n));
  std::string v = n->value<std::string>().value();
  if (choices.size() && std::find(choices.begin(), choices.end(), v) == choices.end()) {
    std::string list;
    for (auto c : choices) list += (list.empty() ? "\"" : ", \"") + std::string(c) + "\"";
    fail(key, "expected one of " + list + ", got \"" + v + "\"");
  }
  return v;
}

std::vector<double> TomlTable::numbers(std::string_view key) {
  used_->emplace_back(key);
  const toml::node* n = get(key);
  if (!n) fail(key, "missing; expected an array of numbers");
  const toml::array* a = n->as_array();
  if (!a) fail(key, "expected an array of numbers, got " + show(*n));
  std::vector<double> out;
  for (const toml::node& e : *a) {
    if (!e.is_number()) fail(key, "expected an array of numbers, found " + show(e));
    const double v = e.value<double>().value();
    if (!std::isfinite(v)) fail(key, "expected finite numbers, found " + show(e));
    out.push_back(v);
  }
  return out;
}

std::vector<std::string> TomlTable::strings(std::string_view key) {
  used_->emplace_back(key);
  const toml::node* n = get(key);
  if (!n) fail(key, "missing; expected an array of strings");
  const toml::array* a = n->as_array();
  if (!a) fail(key, "expected an array of strings, got " + show(*n));
  std::vector<std::string> out;
  for (const toml::node& e : *a) {
    if (!e.is_string()) fail(key, "expected an array of strings, found " + show(e));
    out.push_back(e.value<std::string>().value());
  }
  return out;
}

Vec3 TomlTable::vec3(std::string_view key, const Vec3& fallback) {
  used_->emplace_back(key);
  if (!has(key)) {
    table_->insert_or_assign(key, toml::array{fallback.x(), fallback.y(), fallback.z()});
    return fallback;
  }
  return vec3(key);
}

Vec3 TomlTable::vec3(std::string_view key) {
  const std::vector<double> v = numbers(key);
  if (v.size() != 3) fail(key, "expected 3 numbers [x, y, z], got " + std::to_string(v.size()));
  return {v[0], v[1], v[2]};
}

TomlTable TomlTable::table(std::string_view key) {
  used_->emplace_back(key);
  toml::node* n = table_->get(key);
  if (!n) {
    table_->insert_or_assign(key, toml::table{});
    n = table_->get(key);
  }
  toml::table* t = n->as_table();
  if (!t) fail(key, "expected a table, got " + show(*n));
  return TomlTable(*t, file_, key_path(key));
}

std::vector<TomlTable> TomlTable::tables(std::string_view key) {
  used_->emplace_back(key);
  std::vector<TomlTable> out;
  toml::node* n = table_->get(key);
  if (!n) return out;
  toml::array* a = n->as_array();
  if (!a) fail(key, "expected an array of tables ([[" + std::string(key) + "]]), got " + show(*n));
  for (std::size_t k = 0; k < a->size(); ++k) {
    toml::table* t = (*a)[k].as_table();
    if (!t) fail(key, "expected an array of tables, element " + std::to_string(k) + " is " + show((*a)[k]));
    out.emplace_back(*t, file_, key_path(key) + "[" + std::to_string(k) + "]");
  }
  return out;
}

void TomlTable::finish() const {
  for (auto&& [k, v] : *table_) {
    if (std::find(used_->begin(), used_->end(), k.str()) != used_->end()) continue;
    std::ostringstream m;
    m << file_;
    if (v.source().begin.line > 0) m << ":" << v.source().begin.line;
    m << ": unknown key '" << key_path(k.str()) << "'";
    std::vector<std::string> known(used_->begin(), used_->end());
    known.insert(known.end(), asked_->begin(), asked_->end());
    std::sort(known.begin(), known.end());
    known.erase(std::unique(known.begin(), known.end()), known.end());
    if (!known.empty()) {
      m << "; expected one of:";
      for (const auto& s : known) m << " " << s;
    }
    throw Error(m.str());
  }
}

toml::table parse_toml(std::string_view text, const std::string& file) {
  try {
    return toml::parse(text, file);
  } catch (const toml::parse_error& e) {
    std::ostringstream m;
    m << file << ":" << e.source().begin.line << ": TOML syntax error: " << e.description();
    throw Error(m.str());
  }
}

std::string to_toml_text(const toml::table& table) {
  std::ostringstream s;
  s << table;
  return s.str();
}

}  // namespace screwdem
