#include "app/run_summary_file.h"

#include <cctype>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#include "core/error.h"

namespace screwdem {
namespace {

struct Reader {
  const std::string& s;
  std::size_t at = 0;
  [[noreturn]] void fail(const std::string& what) const {
    throw Error("summary.json: " + what + " at character " + std::to_string(at + 1));
  }
  void skip_space() {
    while (at < s.size() && std::isspace(static_cast<unsigned char>(s[at]))) ++at;
  }
  bool take(char c) {
    skip_space();
    if (at < s.size() && s[at] == c) return ++at, true;
    return false;
  }
  std::string string() {
    if (!take('"')) fail("expected a string");
    std::string out;
    while (at < s.size() && s[at] != '"') {
      if (s[at] == '\\' && at + 1 < s.size()) {
        const char e = s[++at];
        out += e == 'n' ? '\n' : e == 't' ? '\t' : e;
      } else {
        out += s[at];
      }
      ++at;
    }
    if (!take('"')) fail("an unterminated string");
    return out;
  }
  // a number, null, true, false or a flat array, as written
  std::string other() {
    skip_space();
    const std::size_t from = at;
    int depth = 0;
    bool quoted = false;
    while (at < s.size()) {
      const char c = s[at];
      if (quoted) {
        if (c == '\\')
          ++at;
        else if (c == '"')
          quoted = false;
      } else if (c == '"') {
        quoted = true;
      } else if (c == '[') {
        ++depth;
      } else if (c == ']') {
        --depth;
      } else if (depth == 0 && (c == ',' || c == '}')) {
        break;
      }
      ++at;
    }
    std::string v = s.substr(from, at - from);
    while (!v.empty() && std::isspace(static_cast<unsigned char>(v.back()))) v.pop_back();
    return v;
  }
};

}  // namespace

RunSummaryFile RunSummaryFile::parse(const std::string& text) {
  RunSummaryFile out;
  Reader r{text};
  if (!r.take('{')) r.fail("expected an object");
  if (r.take('}')) return out;
  do {
    const std::string key = r.string();
    if (!r.take(':')) r.fail("expected ':'");
    r.skip_space();
    out.values_[key] = r.at < text.size() && text[r.at] == '"' ? r.string() : r.other();
  } while (r.take(','));
  if (!r.take('}')) r.fail("expected '}'");
  return out;
}

std::optional<RunSummaryFile> RunSummaryFile::read(const std::string& path) {
  std::ifstream in(path);
  if (!in) return std::nullopt;
  std::ostringstream s;
  s << in.rdbuf();
  try {
    return parse(s.str());
  } catch (const Error&) {
    return std::nullopt;
  }
}

std::string RunSummaryFile::text(const std::string& key) const {
  const auto it = values_.find(key);
  return it == values_.end() ? std::string() : it->second;
}

double RunSummaryFile::number(const std::string& key) const {
  const auto it = values_.find(key);
  if (it == values_.end() || it->second == "null") return std::numeric_limits<double>::quiet_NaN();
  try {
    return std::stod(it->second);
  } catch (const std::exception&) {
    return std::numeric_limits<double>::quiet_NaN();
  }
}

}  // namespace screwdem
