// Checked reading of TOML tables: every key is typed, range-checked and
// accounted for, and every error names the file, line and key.
#pragma once

#include <cstdint>
#include <initializer_list>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <toml++/toml.h>

#include "core/vec3.h"

namespace screwdem {

/// An allowed interval for a number; `open_lo` excludes the lower bound.
struct Range {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool open_lo = false;
  static Range any() { return {}; }
  static Range positive() { return {0.0, std::numeric_limits<double>::infinity(), true}; }
  static Range non_negative() { return {0.0, std::numeric_limits<double>::infinity(), false}; }
  static Range between(double a, double b) { return {a, b, false}; }
  bool contains(double v) const { return (open_lo ? v > lo : v >= lo) && v <= hi; }
  std::string describe() const;
};

/// A view of one TOML table that remembers which keys were read. Reading a
/// missing key with a default writes the default into the table, so the
/// table ends up as the fully resolved input (stored with every run).
class TomlTable {
 public:
  TomlTable(toml::table& table, std::string file, std::string path);

  bool has(std::string_view key) const;
  /// Count `key` as a known key even if it is not read (an alternative to another).
  void allow(std::string_view key) { used_->emplace_back(key); }
  double number(std::string_view key, double fallback, Range range = Range::any());
  double number(std::string_view key, Range range = Range::any());  // required
  std::int64_t integer(std::string_view key, std::int64_t fallback, std::int64_t lo,
                       std::int64_t hi);
  bool boolean(std::string_view key, bool fallback);
  std::string text(std::string_view key, std::string_view fallback,
                   std::initializer_list<std::string_view> choices = {});
  std::string text(std::string_view key, std::initializer_list<std::string_view> choices = {});
  Vec3 vec3(std::string_view key, const Vec3& fallback);
  Vec3 vec3(std::string_view key);  // required
  std::vector<std::string> strings(std::string_view key);  // required array of strings
  std::vector<double> numbers(std::string_view key);       // required array of numbers

  /// A sub-table; created empty when missing (so its defaults are recorded).
  TomlTable table(std::string_view key);
  /// An array of tables ([[key]]); empty when missing.
  std::vector<TomlTable> tables(std::string_view key);
  /// Throws for every key present but never read ("unknown key").
  void finish() const;

  /// Throw an Error naming the file, the key's line and the key.
  [[noreturn]] void fail(std::string_view key, const std::string& what) const;
  const std::string& file() const { return file_; }
  /// The line of `key` in the file (of the table when the key is missing; 0: unknown).
  int line(std::string_view key) const { return line_of(key); }
  /// The key was in the file (not a default written back into the table).
  bool given(std::string_view key) const;
  std::string key_path(std::string_view key) const;

 private:
  const toml::node* get(std::string_view key) const;
  int line_of(std::string_view key) const;
  toml::table* table_;
  std::string file_, path_;
  std::shared_ptr<std::vector<std::string>> used_;
  // keys asked for with has() (an optional table such as [feeder]): named
  // among those expected when an unknown key is refused, though not read
  std::shared_ptr<std::vector<std::string>> asked_;
};

/// Parse TOML text; a syntax error becomes an Error with file and line.
toml::table parse_toml(std::string_view text, const std::string& file);

/// The table written back as TOML text.
std::string to_toml_text(const toml::table& table);

}  // namespace screwdem
