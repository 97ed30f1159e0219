#include "app/calibration_file.h"

#include <cmath>
#include <filesystem>
#include <sstream>

#include "core/error.h"
#include "core/text_file.h"
#include "core/vec3_text.h"
#include "io/toml_reader.h"

namespace screwdem {

namespace fs = std::filesystem;

namespace {

void read_scenes(TomlTable& root, CalibrationSpec& spec) {
  for (TomlTable& t : root.tables("scenes")) {
    CalibrationScene s;
    s.name = t.text("name");
    s.file = (fs::path(spec.folder) / t.text("file")).lexically_normal().string();
    if (!fs::exists(s.file)) t.fail("file", "no such scene file: " + s.file);
    t.allow("set");  // read as TOML text by read_scene_settings
    t.finish();
    for (const CalibrationScene& other : spec.scenes)
      if (other.name == s.name) t.fail("name", "two scenes named '" + s.name + "'");
    spec.scenes.push_back(std::move(s));
  }
  if (spec.scenes.empty()) root.fail("scenes", "expected at least one [[scenes]] (a bulk test)");
}

// [[scenes]] set = { "key.path" = value }: kept as TOML text for the probe sweeps
void read_scene_settings(toml::table& table, CalibrationSpec& spec) {
  const toml::array* scenes = table["scenes"].as_array();
  for (std::size_t i = 0; scenes && i < scenes->size(); ++i) {
    const toml::table* set = (*scenes)[i].as_table() ? (*(*scenes)[i].as_table())["set"].as_table()
                                                     : nullptr;
    if (!set) continue;
    for (const auto& [key, value] : *set) {
      std::ostringstream text;
      if (const toml::table* inner = value.as_table())
        text << *inner;
      else if (const toml::array* a = value.as_array())
        text << *a;
      else
        value.visit([&](const auto& v) { text << v; });
      spec.scenes[i].settings.emplace_back(std::string(key.str()), text.str());
    }
  }
}

void read_targets(TomlTable& root, CalibrationSpec& spec) {
  for (TomlTable& t : root.tables("targets")) {
    FitTarget f;
    f.scene = t.text("scene", spec.scenes.size() == 1 ? spec.scenes[0].name : "");
    bool known = false;
    for (const CalibrationScene& s : spec.scenes) known = known || s.name == f.scene;
    if (!known) t.fail("scene", "no [[scenes]] named '" + f.scene + "'");
    f.key = t.text("key");
    f.unit = t.text("unit", "-");
    f.value = t.number("value");
    f.uncertainty = t.number("uncertainty", Range::positive());
    // a residual divides by it: a target known to better than a part in a
    // million is beyond what a DEM probe resolves, and 1e-300 made chi^2
    // overflow to a null
    if (f.uncertainty < 1e-6 * std::abs(f.value) || f.uncertainty < 1e-100)
      t.fail("uncertainty", "expected at least 1e-6 of |value| (" + number_text(f.value) +
                                ") and 1e-100, got " + number_text(f.uncertainty));
    t.finish();
    spec.targets.push_back(std::move(f));
  }
  if (spec.targets.empty()) root.fail("targets", "expected at least one [[targets]]");
}

void read_parameters(TomlTable& root, CalibrationSpec& spec) {
  for (TomlTable& t : root.tables("parameters")) {
    FitParameter p;
    p.key = t.text("key");
    for (const FitParameter& other : spec.parameters)
      if (other.key == p.key) t.fail("key", "\"" + p.key + "\" is already a parameter");
    const auto dot = p.key.rfind('.');
    p.label = t.text("label", dot == std::string::npos ? p.key : p.key.substr(dot + 1));
    p.unit = t.text("unit", "-");
    p.low = t.number("min");
    p.high = t.number("max");
    if (!(p.low < p.high)) t.fail("max", "expected max above min");
    p.start = t.number("start", Range::between(p.low, p.high));
    p.step = t.number("step", 0.0, Range::between(0.0, 0.5 * (p.high - p.low)));
    // a difference quotient over a step lost in the rounding of the probes
    // called every parameter "not identifiable"
    if (p.step > 0 && p.step < 1e-6 * (p.high - p.low))
      t.fail("step", "expected 0 (the default step) or at least 1e-6 of max - min (" +
                         number_text(p.high - p.low) + "), got " + number_text(p.step));
    t.finish();
    spec.parameters.push_back(std::move(p));
  }
  if (spec.parameters.empty()) root.fail("parameters", "expected at least one [[parameters]]");
}

}  // namespace

CalibrationSpec read_calibration_text(std::string_view text, const std::string& file) {
  CalibrationSpec spec;
  spec.file = file;
  spec.folder = fs::absolute(fs::path(file)).parent_path().string();
  toml::table table = parse_toml(text, file);
  toml::table copy = table;
  TomlTable root(table, file, "");
  TomlTable c = root.table("calibration");
  spec.name = c.text("name", fs::path(file).stem().string());
  spec.output = c.text("output", "");
  spec.checkpoint_interval = c.number("checkpoint_interval", -1.0);  // -1: not given
  if (spec.checkpoint_interval < 0 && c.given("checkpoint_interval"))
    c.fail("checkpoint_interval", "expected a number of seconds >= 0 (0: no checkpoints)");
  spec.settings.max_rounds = static_cast<int>(c.integer("rounds", 8, 1, 100));
  spec.settings.tolerance = c.number("tolerance", 0.01, Range::between(1e-6, 0.5));
  spec.settings.max_step = c.number("max_step", 0.5, Range::between(1e-3, 1.0));
  spec.settings.identifiable = c.number("identifiable", 1.0, Range::positive());
  spec.settings.resolution = c.number("resolution", 0.25, Range::between(1e-6, 1.0));
  c.finish();
  read_scenes(root, spec);
  read_scene_settings(copy, spec);
  read_targets(root, spec);
  read_parameters(root, spec);
  root.finish();
  check_fit_problem(spec.parameters, spec.targets);
  return spec;
}

CalibrationSpec read_calibration_file(const std::string& path) {
  return read_calibration_text(read_text_file(path, "a calibration file"), path);
}

}  // namespace screwdem
