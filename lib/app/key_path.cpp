#include "app/key_path.h"

#include <cctype>

#include "core/error.h"

namespace screwdem {
namespace {

bool key_char(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-';
}

// the element of the array of tables `a` that `s` names (Array: toml::array,
// const or not)
template <class Array>
auto element(Array& a, const KeySegment& s) -> decltype(a[0].as_table()) {
  if (s.index) {
    if (*s.index >= a.size())
      throw Error("'" + s.key + "' has " + std::to_string(a.size()) + " elements, there is no [" +
                  std::to_string(*s.index) + "]");
    auto* t = a[*s.index].as_table();
    if (!t) throw Error("'" + s.key + "[" + std::to_string(*s.index) + "]' is not a table");
    return t;
  }
  std::string names;
  for (auto& n : a)
    if (auto* t = n.as_table()) {
      const std::optional<std::string> v = (*t)["name"].template value<std::string>();
      if (v && *v == s.name) return t;
      if (v) names += (names.empty() ? "" : ", ") + *v;
    }
  throw Error("no element of '" + s.key + "' is named \"" + s.name + "\"" +
              (names.empty() ? std::string() : " (named: " + names + ")"));
}

[[noreturn]] void bad_path(const std::string& text, const std::string& what) {
  throw Error("bad key path \"" + text + "\": " + what +
              "; expected keys joined by dots, e.g. contact.cohesion or walls[screw].motion.rpm");
}

}  // namespace

KeyPath parse_key_path(std::string_view text) {
  KeyPath p;
  p.text = std::string(text);
  std::size_t at = 0;
  auto bad = [&](const std::string& what) { bad_path(p.text, what); };
  while (true) {
    KeySegment s;
    while (at < text.size() && key_char(text[at])) s.key += text[at++];
    if (s.key.empty()) bad("an empty key at character " + std::to_string(at + 1));
    if (at < text.size() && text[at] == '[') {
      const std::size_t close = text.find(']', at);
      if (close == std::string_view::npos) bad("an unclosed [");
      const std::string inside(text.substr(at + 1, close - at - 1));
      if (inside.empty()) bad("an empty []");
      s.element = true;
      bool digits = true;
      for (char c : inside) digits = digits && std::isdigit(static_cast<unsigned char>(c));
      if (digits)
        s.index = std::stoul(inside);
      else
        s.name = inside;
      at = close + 1;
    }
    p.segments.push_back(std::move(s));
    if (at == text.size()) break;
    if (text[at] != '.')
      bad(std::string("'") + text[at] + "' at character " + std::to_string(at + 1));
    ++at;
  }
  return p;
}

void set_at(toml::table& root, const KeyPath& path, const toml::node& value) {
  toml::table* t = &root;
  for (std::size_t k = 0; k < path.segments.size(); ++k) {
    const KeySegment& s = path.segments[k];
    const bool last = k + 1 == path.segments.size();
    if (last && !s.element) {
      t->insert_or_assign(s.key, value);
      return;
    }
    toml::node* n = t->get(s.key);
    if (s.element) {
      toml::array* a = n ? n->as_array() : nullptr;
      if (!a)
        throw Error("'" + s.key + "' is not an array of tables ([[" + s.key + "]]) in the scene");
      toml::table* e = element(*a, s);
      if (last) {
        const toml::table* v = value.as_table();
        if (!v) throw Error("'" + s.key + "[...]' is a table; give a table as its value");
        *e = *v;
        return;
      }
      t = e;
      continue;
    }
    if (!n) {
      t->insert_or_assign(s.key, toml::table{});
      n = t->get(s.key);
    }
    t = n->as_table();
    if (!t) throw Error("'" + s.key + "' is not a table in the scene");
  }
}

const toml::node* find_at(const toml::table& root, const KeyPath& path) {
  const toml::node* n = &root;
  for (const KeySegment& s : path.segments) {
    const toml::table* t = n->as_table();
    if (!t) return nullptr;
    n = t->get(s.key);
    if (!n) return nullptr;
    if (s.element) {
      const toml::array* a = n->as_array();
      if (!a) return nullptr;
      try {
        n = element(*a, s);
      } catch (const Error&) {
        return nullptr;
      }
    }
  }
  return n;
}

void erase_at(toml::table& root, const KeyPath& path) {
  if (path.segments.back().element) return;
  KeyPath parent = path;
  parent.segments.pop_back();
  toml::node* n = parent.segments.empty() ? &root : const_cast<toml::node*>(find_at(root, parent));
  if (toml::table* t = n ? n->as_table() : nullptr) t->erase(path.leaf());
}

}  // namespace screwdem
