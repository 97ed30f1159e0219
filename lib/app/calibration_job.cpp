#include "app/calibration_job.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>
#include <toml++/toml.h>

#include "app/calibration_report.h"
#include "app/sweep_file.h"
#include "app/sweep_plan.h"
#include "app/sweep_runner.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "core/stop_signals.h"

namespace screwdem {

namespace fs = std::filesystem;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string quoted(const std::string& s) {
  std::ostringstream o;
  o << toml::value<std::string>(s);
  return o.str();
}

std::string value_text(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", v);
  std::string s = text;
  // a float in TOML, so that a key expecting a number never gets a string
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
  return s;
}

// the probe of one scene at one point as a one-case sweep file
std::string probe_sweep_text(const CalibrationSpec& spec, const CalibrationScene& scene,
                             const FitPoint& point) {
  std::ostringstream s;
  s << "[sweep]\nname = " << quoted(scene.name) << "\nbase = " << quoted(scene.file)
    << "\nshare_beds = false\n";
  if (spec.checkpoint_interval > 0) s << "checkpoint_interval = " << spec.checkpoint_interval << "\n";
  s << "[set]\n";
  for (const auto& [key, value] : scene.settings) s << quoted(key) << " = " << value << "\n";
  s << "[parameters]\n";
  for (std::size_t k = 0; k < point.size(); ++k)
    s << quoted(spec.parameters[k].key) << " = [" << value_text(point[k]) << "]\n";
  s << "[labels]\n";
  for (const FitParameter& p : spec.parameters) s << quoted(p.key) << " = " << quoted(p.label) << "\n";
  return s.str();
}

std::uint64_t fnv1a(const std::string& text) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : text) h = (h ^ c) * 1099511628211ull;
  return h;
}

// every scene at every point as one sweep plan: tasks named SCENE_NAME
SweepPlan round_plan(const CalibrationSpec& spec, const std::vector<FitPoint>& points) {
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const std::string file = (fs::path(spec.folder) / "calibration-probe.toml").string();
  SweepPlan plan;
  for (const CalibrationScene& scene : spec.scenes)
    for (const FitPoint& point : points) {
      // the probe sweep is written here from the calibration file: a value
      // its scene refuses is named in the user's file, with the sweep's words
      SweepPlan one;
      try {
        one = make_plan(read_sweep_text(probe_sweep_text(spec, scene, point), file), cores);
      } catch (const Error& e) {
        throw Error(spec.file + ": scene '" + scene.name + "' (" + scene.file +
                    ") refuses a probe of the parameters: " + e.what());
      }
      if (plan.tasks.empty()) plan.spec = one.spec;
      SweepTask t = one.tasks.back();
      t.name = scene.name + "_" + t.name;
      t.folder = "cases/" + t.name;
      plan.tasks.push_back(std::move(t));
    }
  plan.spec.name = spec.name;
  plan.beds = 0;
  std::string all;
  for (const SweepTask& t : plan.tasks) all += t.name + '\0' + t.scene_text + '\0';
  char hex[20];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(fnv1a(all)));
  plan.hash = hex;
  return plan;
}

std::string points_text(const std::vector<FitPoint>& points) {
  std::ostringstream s;
  for (const FitPoint& p : points) {
    for (double v : p) s << value_text(v) << " ";
    s << "\n";
  }
  return s.str();
}

std::vector<FitPoint> points_of(const std::string& text) {
  std::vector<FitPoint> points;
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);) {
    std::istringstream in(line);
    FitPoint p;
    for (double v; in >> v;) p.push_back(v);
    if (!p.empty()) points.push_back(p);
  }
  return points;
}

SweepRunOptions sweep_options(const CalibrationJobOptions& o) {
  SweepRunOptions s;
  s.out = o.out;
  s.screwdem = o.screwdem;
  s.jobs = o.jobs;
  s.threads = o.threads;
  s.progress = o.progress;
  return s;
}

std::string slurp(const fs::path& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// the node at `key` ("a.b[2]") in a summary's JSON, or nullptr
const nlohmann::json* summary_node(const nlohmann::json& j, const std::string& key) {
  if (j.is_discarded()) return nullptr;
  const nlohmann::json* at = &j;
  std::size_t i = 0;
  while (i < key.size() && at) {
    if (key[i] == '.') ++i;
    if (key[i] == '[') {
      const std::size_t close = key.find(']', i);
      if (close == std::string::npos || !at->is_array()) return nullptr;
      const std::string digits = key.substr(i + 1, close - i - 1);
      if (digits.empty() || digits.find_first_not_of("0123456789") != std::string::npos)
        return nullptr;
      const std::size_t index = std::stoul(digits);
      at = index < at->size() ? &(*at)[index] : nullptr;
      i = close + 1;
      continue;
    }
    const std::size_t end = key.find_first_of(".[", i);
    const std::string name = key.substr(i, end == std::string::npos ? std::string::npos : end - i);
    at = at->is_object() && at->contains(name) ? &(*at)[name] : nullptr;
    i = end == std::string::npos ? key.size() : end;
  }
  return at;
}

// a target's value in a completed probe's summary.json: a number, or NaN
// where the run has none (null: not measured in it); a key that names
// nothing there, or no number, is a mistake of the calibration file,
// refused with the numbers the summary does give
double target_value(const std::string& summary, const FitTarget& target, const fs::path& path,
                    const std::string& file) {
  const nlohmann::json j = nlohmann::json::parse(summary, nullptr, false);
  const nlohmann::json* at = summary_node(j, target.key);
  if (at && at->is_number()) return at->get<double>();
  if (at && at->is_null()) return kNaN;
  std::string numbers;
  if (j.is_object())
    for (const auto& [key, value] : j.items()) {
      if (value.is_number() || value.is_null()) numbers += " " + key;
      if (value.is_array()) numbers += " " + key + "[i]";
      if (value.is_object()) numbers += " " + key + ".KEY";
    }
  throw Error(file + ": targets: key \"" + target.key + "\" names no number in " + path.string() +
              (at ? " (it is " + std::string(at->type_name()) + ")" : "") +
              "; the numbers there:" + numbers);
}

// the round's probes run, then each target read from its scene's summary.json
struct Evaluation {
  const CalibrationSpec& spec;
  const CalibrationJobOptions& options;
  RankChannel* channel;
  CalibrationJobResult& result;
  std::vector<std::string> counted;  // probe folders whose particle-steps are summed

  std::optional<std::vector<std::vector<double>>> operator()(const std::vector<FitPoint>& points) {
    const SweepPlan plan = round_plan(spec, points);
    SweepOutcome outcome;
    if (channel) {
      for (int rank = 1; rank < channel->size(); ++rank)
        channel->send(rank, {0, "round", -1, points_text(points)});
      outcome = run_sweep_coordinator(plan, sweep_options(options), *channel);
    } else {
      outcome = run_sweep_here(plan, sweep_options(options));
    }
    for (const std::string& f : outcome.failures) std::fprintf(stderr, "failed: %s\n", f.c_str());
    if (outcome.stopped || StopSignals::requested() != 0 || outcome.not_started > 0)
      return std::nullopt;
    std::vector<std::vector<double>> values(points.size(),
                                            std::vector<double>(spec.targets.size(), kNaN));
    for (std::size_t s = 0, task = 0; s < spec.scenes.size(); ++s)
      for (std::size_t p = 0; p < points.size(); ++p, ++task) {
        const fs::path dir = fs::path(options.out) / plan.tasks[task].folder;
        const std::string text = slurp(dir / "summary.json");
        const bool completed = text.find("\"status\": \"completed\"") != std::string::npos;
        if (!completed) ++result.failed;
        const std::string folder = dir.string();
        if (completed && std::find(counted.begin(), counted.end(), folder) == counted.end()) {
          counted.push_back(folder);
          result.particle_steps += summary_value(text, "steps") * summary_value(text, "particles");
        }
        for (std::size_t t = 0; t < spec.targets.size(); ++t)
          if (completed && spec.targets[t].scene == spec.scenes[s].name)
            values[p][t] = target_value(text, spec.targets[t], dir / "summary.json", spec.file);
      }
    return values;
  }
};

}  // namespace

double summary_value(const std::string& json_text, const std::string& key) {
  const nlohmann::json j = nlohmann::json::parse(json_text, nullptr, false);
  const nlohmann::json* at = summary_node(j, key);
  return at && at->is_number() ? at->get<double>() : kNaN;
}

CalibrationJobResult run_calibration_job(const CalibrationSpec& spec,
                                         const CalibrationJobOptions& options,
                                         RankChannel* channel) {
  fs::create_directories(options.out);
  CalibrationJobResult r;
  Evaluation evaluate{spec, options, channel, r, {}};
  r.fit = fit_parameters(spec.parameters, spec.targets, spec.settings,
                         [&](const std::vector<FitPoint>& points) { return evaluate(points); });
  if (channel)
    for (int rank = 1; rank < channel->size(); ++rank) channel->send(rank, {0, "finish", -1, ""});
  r.json = (fs::path(options.out) / "calibration.json").string();
  r.markdown = (fs::path(options.out) / "calibration.md").string();
  r.report = calibration_markdown(spec, r.fit, r.particle_steps);
  write_file_atomically(r.json, calibration_json(spec, r.fit, r.particle_steps));
  write_file_atomically(r.markdown, r.report);
  return r;
}

void run_calibration_worker(const CalibrationSpec& spec, const CalibrationJobOptions& options,
                            RankChannel& channel) {
  serve_sweep_rounds(channel, [&](const std::string& round) {
    run_sweep_worker(round_plan(spec, points_of(round)), sweep_options(options), channel);
  });
}

}  // namespace screwdem
