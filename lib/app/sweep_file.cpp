#include "app/sweep_file.h"

#include <algorithm>
#include <charconv>
#include <cstdio>
#include <filesystem>
#include <map>
#include <string>

#include "core/error.h"
#include "core/text_file.h"
#include "io/scene_file.h"
#include "io/toml_reader.h"

namespace screwdem {
namespace {

namespace fs = std::filesystem;

int line_of(const toml::node& n) { return static_cast<int>(n.source().begin.line); }

// the keys of a table as dotted paths to their values (unquoted dotted keys
// make nested tables: feeder.screw = [...] is [parameters.feeder] screw), in
// the order of the file
struct Entry {
  std::string key;
  const toml::node* value;
};
void flatten(const toml::table& t, const std::string& prefix, std::vector<Entry>& out) {
  for (auto&& [k, v] : t) {
    const std::string key =
        prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
    if (const toml::table* sub = v.as_table(); sub && !sub->is_inline())
      flatten(*sub, key, out);
    else
      out.push_back({key, &v});
  }
}
std::vector<Entry> entries(const toml::table& t) {
  std::vector<Entry> out;
  flatten(t, "", out);
  std::stable_sort(out.begin(), out.end(), [](const Entry& a, const Entry& b) {
    const auto& x = a.value->source().begin;
    const auto& y = b.value->source().begin;
    return x.line != y.line ? x.line < y.line : x.column < y.column;
  });
  return out;
}

std::string number_label(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

}  // namespace

std::size_t SweepSpec::case_count() const {
  std::size_t n = 1;
  for (const SweepParameter& p : parameters) n *= p.values.size();
  return n;
}

std::string SweepSpec::where(int line) const {
  return line > 0 ? file + ":" + std::to_string(line) : file;
}

const SweepParameter* SweepSpec::parameter(const std::string& key) const {
  for (const SweepParameter& p : parameters)
    if (p.path.text == key) return &p;
  return nullptr;
}

std::string sanitise_name(std::string_view text) {
  std::string out;
  for (char c : text) {
    const bool ok =
        std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '+' || c == '-' || c == '_';
    out += ok ? c : '-';
  }
  return out;
}

std::string value_label(const toml::node& value) {
  if (const auto* s = value.as_string()) {
    const std::string v = s->get();
    const fs::path p(v);
    const std::string ext = p.extension().string();
    const bool path_like = v.find('/') != std::string::npos || ext == ".toml" || ext == ".stl" ||
                           ext == ".obj" || ext == ".ply";
    return path_like ? p.stem().string() : v;
  }
  if (const auto* i = value.as_integer()) return std::to_string(i->get());
  if (const auto* f = value.as_floating_point()) return number_label(f->get());
  if (const auto* b = value.as_boolean()) return b->get() ? "true" : "false";
  std::string out;
  if (const auto* a = value.as_array())
    for (const toml::node& e : *a) out += (out.empty() ? "" : "x") + value_label(e);
  if (const auto* t = value.as_table())
    for (auto&& [k, v] : *t)
      out += (out.empty() ? "" : "x") + std::string(k.str()) + "-" + value_label(v);
  return out;
}

namespace {

// [sweep] => name, base scene, output, checkpoints, bed sharing
void read_sweep_table(TomlTable& root, const std::string& file, SweepSpec& spec) {
  TomlTable sweep = root.table("sweep");
  spec.name = sweep.text("name", fs::path(file).stem().string());
  if (spec.name.empty() || sanitise_name(spec.name) != spec.name)
    sweep.fail("name",
               "expected a name of letters, digits and . _ + - only, got \"" + spec.name + "\"");
  const std::string base = sweep.text("base", "builtin");
  spec.output = sweep.text("output", "");
  spec.checkpoint_interval = sweep.number("checkpoint_interval", -1.0, Range::any());
  // -1: not given (the base's, else a tenth of the run), written back as the default
  if (spec.checkpoint_interval < 0 && sweep.given("checkpoint_interval"))
    sweep.fail("checkpoint_interval", "expected a number of seconds >= 0 (0: no checkpoints)");
  spec.share_beds = sweep.boolean("share_beds", true);
  sweep.finish();
  if (base == "builtin") {
    spec.base_label = "the built-in default scene";
    spec.base_text = std::string(builtin_scene_text());
  } else {
    const fs::path p(base);
    spec.base_file = (p.is_absolute() ? p : fs::path(spec.folder) / p).lexically_normal().string();
    spec.base_label = base;
    try {
      spec.base_text = read_text_file(spec.base_file, "the base scene");
    } catch (const Error& e) {
      sweep.fail("base", e.what());
    }
  }
}

// [set] (one value each) or [parameters] (`varied`: arrays of values) =>
// key paths with their values and lines
std::vector<SweepParameter> read_values(TomlTable& root, const toml::table& table,
                                        const SweepSpec& spec, const char* section, bool varied) {
  std::vector<SweepParameter> out;
  root.allow(section);
  const toml::table* t = table[section].as_table();
  if (!t) {
    if (table.contains(section)) root.fail(section, "expected a table of key paths");
    return out;
  }
  for (const Entry& e : entries(*t)) {
    SweepParameter p;
    p.line = line_of(*e.value);
    const std::string at = spec.where(p.line) + ": " + section + ".\"" + e.key + "\": ";
    try {
      p.path = parse_key_path(e.key);
    } catch (const Error& err) {
      throw Error(at + err.what());
    }
    // each case's scene is named after the case (its files' stem in its folder)
    if (p.path.text == "scene.name")
      throw Error(at + "the sweep names each case's scene after the case; scene.name cannot be "
                       "set or varied");
    if (!varied) {
      p.values.push_back(*e.value);
      p.value_lines.push_back(p.line);
    } else {
      const toml::array* a = e.value->as_array();
      if (!a || a->empty())
        throw Error(at + "expected a non-empty array of the values to run, e.g. [0, 5, 10]");
      p.values = *a;
      for (const toml::node& v : *a)
        p.value_lines.push_back(line_of(v) > 0 ? line_of(v) : p.line);
      // each value's case-name label once (a map, not every pair: a list of
      // 200 000 values took minutes)
      std::map<std::string, std::size_t> first;
      for (std::size_t i = 0; i < a->size(); ++i) {
        const auto [at_label, fresh] = first.emplace(value_label((*a)[i]), i);
        if (!fresh)
          throw Error(at + "values " + std::to_string(at_label->second + 1) + " and " +
                      std::to_string(i + 1) + " are the same in a case name (\"" +
                      at_label->first + "\")");
      }
    }
    for (const SweepParameter& q : out)
      if (q.path.text == p.path.text) throw Error(at + "given twice");
    out.push_back(std::move(p));
  }
  return out;
}

// [labels] => each parameter's label: the last key, the whole path where
// two would clash, or the one given
void read_labels(TomlTable& root, const toml::table& table, SweepSpec& spec) {
  root.allow("labels");
  const toml::table* labels = table["labels"].as_table();
  std::vector<Entry> given;
  if (labels) given = entries(*labels);
  for (const Entry& e : given) {
    SweepParameter* p = nullptr;
    for (SweepParameter& q : spec.parameters)
      if (q.path.text == e.key) p = &q;
    const std::string at = spec.where(line_of(*e.value)) + ": labels.\"" + e.key + "\": ";
    if (!p) throw Error(at + "not a key path of [parameters]");
    const std::optional<std::string> v = e.value->value<std::string>();
    if (!v || v->empty() || sanitise_name(*v) != *v)
      throw Error(at + "expected a short name of letters, digits and . _ + - only");
    p->label = *v;
  }
  for (SweepParameter& p : spec.parameters) {
    if (!p.label.empty()) continue;
    p.label = p.path.leaf();
    for (const SweepParameter& q : spec.parameters)
      if (&q != &p && q.path.leaf() == p.path.leaf()) p.label = sanitise_name(p.path.text);
  }
  for (std::size_t i = 0; i < spec.parameters.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (spec.parameters[i].label == spec.parameters[j].label)
        throw Error(spec.where(spec.parameters[i].line) + ": parameters.\"" +
                    spec.parameters[i].path.text + "\": its label \"" + spec.parameters[i].label +
                    "\" is also that of \"" + spec.parameters[j].path.text +
                    "\"; give one in [labels]");
}

// [report] => the parameters the plots use (design, cohesion, speed) and the
// speed at which designs are compared
void read_report(TomlTable& root, SweepSpec& spec) {
  TomlTable rep = root.table("report");
  auto role = [&](const char* key, const char* fallback) {
    const bool given = rep.has(key);
    const std::string k = rep.text(key, spec.parameter(fallback) ? fallback : "");
    if (given && !k.empty() && !spec.parameter(k))
      rep.fail(key, "\"" + k + "\" is not a key path of [parameters]");
    return k;
  };
  spec.report.design = role("design", "feeder.screw");
  spec.report.cohesion = role("cohesion", "contact.cohesion");
  spec.report.speed = role("speed", "feeder.rpm");
  spec.report.compare_speed = rep.number("compare_speed", -1.0);
  if (const SweepParameter* sp = spec.parameter(spec.report.speed)) {
    std::vector<double> speeds;
    for (const toml::node& v : sp->values)
      if (v.is_number()) speeds.push_back(v.value<double>().value());
    if (speeds.size() != sp->values.size())
      rep.fail("speed", "the speed parameter's values must be numbers");
    const bool given = spec.report.compare_speed >= 0;
    if (given &&
        std::find(speeds.begin(), speeds.end(), spec.report.compare_speed) == speeds.end())
      rep.fail("compare_speed", "expected one of the values of " + spec.report.speed);
    if (!given) {
      // the study compares its designs at 600 rpm; else the middle speed
      const auto at600 = std::find(speeds.begin(), speeds.end(), 600.0);
      spec.report.compare_speed = at600 != speeds.end() ? 600.0 : speeds[speeds.size() / 2];
    }
  }
  if (const SweepParameter* cp = spec.parameter(spec.report.cohesion))
    for (const toml::node& v : cp->values)
      if (!v.is_number()) rep.fail("cohesion", "the cohesion parameter's values must be numbers");
  rep.finish();
}

}  // namespace

// The sweep file's tables in order, each by its stage.
SweepSpec read_sweep_text(std::string_view text, const std::string& file) {
  SweepSpec spec;
  spec.file = file;
  spec.text = std::string(text);
  std::error_code ec;
  const fs::path abs = fs::absolute(fs::path(file), ec);
  spec.folder = abs.parent_path().string();
  toml::table table = parse_toml(text, file);
  TomlTable root(table, file, "");

  read_sweep_table(root, file, spec);
  spec.settings = read_values(root, table, spec, "set", false);
  spec.parameters = read_values(root, table, spec, "parameters", true);
  if (spec.parameters.empty())
    root.fail("parameters",
              "a sweep needs a [parameters] table with at least one key path to vary");
  // the cases are planned, listed and tabled all at once: a product past
  // this is a mistake (a million cases took minutes and gigabytes to list)
  constexpr double kMaxCases = 1e5;
  double cases = 1;
  for (const SweepParameter& p : spec.parameters) cases *= static_cast<double>(p.values.size());
  if (cases > kMaxCases) {
    std::string sizes;
    for (const SweepParameter& p : spec.parameters)
      sizes += (sizes.empty() ? "" : " x ") + std::to_string(p.values.size());
    char count[32];
    std::snprintf(count, sizeof count, cases < 1e15 ? "%.0f" : "%.3g", cases);
    root.fail("parameters", "the product of the values is " + sizes + " = " + count +
                                " cases, more than the 100000 a sweep may plan; split it");
  }
  // a [feeder] key on a base without the table would build the study's
  // full-size feeder from the defaults around it, without a word
  const bool base_has_feeder = parse_toml(spec.base_text, spec.base_label).contains("feeder");
  for (const std::vector<SweepParameter>* values : {&spec.settings, &spec.parameters})
    for (const SweepParameter& p : *values)
      if (!base_has_feeder && p.path.segments.front().key == "feeder")
        throw Error(spec.where(p.line) + ": \"" + p.path.text + "\": the base scene (" +
                    spec.base_label + ") has no [feeder] table to set it in");
  for (const SweepParameter& p : spec.parameters)
    for (const SweepParameter& s : spec.settings)
      if (p.path.text == s.path.text)
        throw Error(spec.where(s.line) + ": set.\"" + s.path.text + "\": also a parameter (line " +
                    std::to_string(p.line) + "); give it in one of them");
  read_labels(root, table, spec);
  read_report(root, spec);
  root.finish();
  return spec;
}

SweepSpec read_sweep_file(const std::string& path) {
  return read_sweep_text(read_text_file(path, "the sweep file"), path);
}

}  // namespace screwdem
