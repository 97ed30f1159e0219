// Key paths into a scene's TOML table: "feeder.screw", "contact.cohesion",
// "walls[2].motion.rpm", "walls[screw].file" (an element of an array of
// tables by its index or by its `name`), so a sweep can set any scene value.
#pragma once

#include <toml++/toml.h>

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace screwdem {

/// One step of a key path: a key, and for an array of tables ([[walls]])
/// the element, by index or by the value of its `name` key.
struct KeySegment {
  std::string key;
  bool element = false;              ///< "key[...]"
  std::optional<std::size_t> index;  ///< "key[2]"
  std::string name;                  ///< "key[screw]"
};

struct KeyPath {
  std::string text;  ///< as written
  std::vector<KeySegment> segments;
  /// The last key ("cohesion" of "contact.cohesion").
  const std::string& leaf() const { return segments.back().key; }
};

/// Parse "a.b[2].c". Throws Error (without file or line: the caller adds
/// them) for an empty segment, a bad character or an unclosed bracket.
KeyPath parse_key_path(std::string_view text);

/// Put `value` at `path` in `root`, replacing what is there and creating
/// missing tables on the way. Throws Error when an element is not there
/// (index out of range, no element of that name) or a step is not a table.
void set_at(toml::table& root, const KeyPath& path, const toml::node& value);

/// The node at `path`, or nullptr.
const toml::node* find_at(const toml::table& root, const KeyPath& path);

/// Remove the node at `path` if it is there.
void erase_at(toml::table& root, const KeyPath& path);

}  // namespace screwdem
