#include "app/range_job.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>
#include <toml++/toml.h>

#include "app/feeder_verdict.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "core/stop_signals.h"
#include "core/text_file.h"
#include "io/toml_reader.h"
#include "app/sweep_file.h"
#include "app/sweep_plan.h"
#include "app/sweep_runner.h"

namespace screwdem {

namespace fs = std::filesystem;

namespace {

// a TOML string literal (the round's sweep file)
std::string quoted(const std::string& s) {
  std::ostringstream o;
  o << toml::value<std::string>(s);
  return o.str();
}

// a design name stays a name; a file becomes absolute (the sweep file lives in `out`)
std::string screw_value(const std::string& screw) {
  if (screw.find('.') == std::string::npos && screw.find('/') == std::string::npos) return screw;
  return fs::absolute(screw).string();
}

// one round's probes as a sweep file over contact.cohesion
std::string round_sweep_text(const RangeJobSpec& spec, const std::vector<double>& cohesions) {
  std::ostringstream s;
  s << "[sweep]\nname = \"range\"\nbase = "
    << quoted(spec.base == "builtin" ? spec.base : fs::absolute(spec.base).string()) << "\n"
    << "share_beds = false\ncheckpoint_interval = 0.5\n[set]\n";
  for (const auto& [key, value] : range_protocol_settings(spec))
    s << quoted(key) << " = " << value << "\n";
  s << "[parameters]\n\"contact.cohesion\" = [";
  for (std::size_t i = 0; i < cohesions.size(); ++i) s << (i ? ", " : "") << cohesion_label(cohesions[i]);
  s << "]\n[labels]\n\"contact.cohesion\" = \"cohesion\"\n";
  return s.str();
}

fs::path probe_dir(const RangeJobSpec& spec, double k) {
  return fs::path(spec.out) / "cases" / ("cohesion=" + cohesion_label(k));
}

// the finished probe in `dir` judged by the protocol; false when not finished
bool judge_probe(const fs::path& dir, double k, RangeProbe& probe) {
  const auto j = judge_run_folder(dir.string(), "", "k = " + cohesion_label(k) + " |mg|");
  if (!j) return false;
  // a probe too short to judge is no evidence either way: counted as flowing
  // it ended a range of probes that had never turned long enough
  if (j->regime.regime == FlowRegime::too_short)
    throw Error(dir.string() + ": the probe at k = " + cohesion_label(k) +
                " |mg| is too short to judge (" + j->regime.reason + "); give a longer --duration");
  probe.cohesion = k;
  probe.arched = ends_working_range(j->regime.regime);
  probe.regime = regime_name(j->regime.regime);
  probe.reason = j->regime.reason;
  return true;
}

// every finished probe in the output folder (those of earlier rounds and sessions)
std::vector<RangeProbe> finished_probes(const RangeJobSpec& spec) {
  std::vector<RangeProbe> probes;
  const fs::path cases = fs::path(spec.out) / "cases";
  if (!fs::is_directory(cases)) return probes;
  for (const auto& entry : fs::directory_iterator(cases)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind("cohesion=", 0) != 0) continue;
    const double k = std::stod(name.substr(9));
    RangeProbe p;
    if (judge_probe(entry.path(), k, p)) probes.push_back(p);
  }
  return probes;
}

std::string round_file(const RangeJobSpec& spec) {
  return (fs::path(spec.out) / "range-round.toml").string();
}

// how each rank runs a round's probes: its share of them side by side
SweepRunOptions round_options(const RangeJobSpec& spec, int ranks) {
  SweepRunOptions o;
  o.out = spec.out;
  o.screwdem = spec.screwdem;
  const int probes = std::max({1, spec.search.parallel, ranks});
  o.jobs = spec.jobs > 0 ? spec.jobs : (probes + ranks - 1) / ranks;
  o.threads = spec.threads;
  o.progress = spec.progress;
  return o;
}

std::string range_json(const RangeJobSpec& spec, const RangeJobResult& r) {
  nlohmann::ordered_json o;
  o["screw"] = spec.screw;
  o["rpm"] = spec.rpm;
  o["base"] = spec.base;
  o["duration_s"] = spec.duration;
  o["cohesion_bounds"] = {spec.search.low, spec.search.high};
  o["resolution"] = spec.search.resolution;
  o["done"] = r.answer.done;
  o["answer"] = r.answer.summary;
  o["flows_up_to"] = r.answer.flows_up_to;
  o["arch_from"] = r.answer.arch_from;
  o["monotone"] = r.answer.monotone;
  o["probes"] = nlohmann::ordered_json::array();
  for (const RangeProbe& p : r.probes)
    o["probes"].push_back({{"cohesion", p.cohesion}, {"regime", p.regime}, {"reason", p.reason}});
  return o.dump(2) + "\n";
}

}  // namespace

std::vector<std::pair<std::string, std::string>> range_protocol_settings(const RangeJobSpec& spec) {
  std::vector<std::pair<std::string, std::string>> s = {
      {"feeder.screw", quoted(screw_value(spec.screw))},
      {"feeder.rpm", cohesion_label(spec.rpm)},
      {"feeder.refill", "false"},
      {"run.duration", cohesion_label(spec.duration)},
      {"output.snapshot_interval", "0.1"},
      {"measure.arch_time", "0.5"},
  };
  // the user's settings replace the protocol's of the same key
  for (const auto& [key, value] : spec.settings) {
    auto same = std::find_if(s.begin(), s.end(), [&](const auto& kv) { return kv.first == key; });
    if (same != s.end())
      same->second = value;
    else
      s.emplace_back(key, value);
  }
  return s;
}

namespace {

// the base scene is a feeder's: the protocol sets [feeder] keys, which on
// any other scene would build the study's full-size feeder without a word
void require_feeder_base(const RangeJobSpec& spec) {
  if (spec.base == "builtin") return;
  const toml::table base = parse_toml(read_text_file(spec.base, "a base scene"), spec.base);
  if (!base.contains("feeder"))
    throw Error(spec.base + ": the working range needs a feeder scene (a [feeder] table); this "
                            "scene has none");
}

}  // namespace

RangeJobResult run_range_job(const RangeJobSpec& given, RankChannel* channel) {
  require_feeder_base(given);
  RangeJobSpec spec = given;
  const int ranks = channel ? channel->size() : 1;
  // every rank gets a probe in each round (the first round: the two ends)
  spec.search.parallel = std::max(spec.search.parallel, ranks);
  RangeJobResult r;
  fs::create_directories(spec.out);
  r.json = (fs::path(spec.out) / "range.json").string();
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  r.probes = finished_probes(spec);
  double round_seconds = 0;
  int rounds = 0;
  for (;;) {
    r.answer = range_answer(spec.search, r.probes);
    write_file_atomically(r.json, range_json(spec, r));
    const std::vector<double> next = next_probes(spec.search, r.probes);
    if (next.empty() || r.stopped || r.failed > 0) break;

    std::string list;
    for (double k : next) list += (list.empty() ? "" : ", ") + cohesion_label(k);
    std::printf("range: %zu probes done; %s; next k = %s |mg|", r.probes.size(),
                r.answer.summary.c_str(), list.c_str());
    if (rounds > 0) std::printf(" (a round takes about %.0f min)", round_seconds / rounds / 60);
    std::printf("\n");
    std::fflush(stdout);

    // the round: a sweep of its probes in the range's folder
    const std::string file = round_file(spec);
    const std::string text = round_sweep_text(spec, next);
    write_file_atomically(file, text);
    const SweepPlan plan = make_plan(read_sweep_text(text, file), cores);
    const SweepRunOptions o = round_options(spec, ranks);
    const auto t0 = std::chrono::steady_clock::now();
    SweepOutcome outcome;
    if (channel) {
      for (int rank = 1; rank < ranks; ++rank) channel->send(rank, {0, "round", -1, text});
      outcome = run_sweep_coordinator(plan, o, *channel);
    } else {
      outcome = run_sweep_here(plan, o);
    }
    round_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    ++rounds;
    r.stopped = outcome.stopped || StopSignals::requested() != 0;
    r.failed = outcome.failed;
    for (const std::string& f : outcome.failures) std::fprintf(stderr, "failed: %s\n", f.c_str());

    std::size_t judged = 0;
    for (double k : next) {
      RangeProbe p;
      if (!judge_probe(probe_dir(spec, k), k, p)) continue;
      ++judged;
      std::printf("probe k = %s |mg|: %s: %s\n", cohesion_label(k).c_str(), p.regime.c_str(),
                  p.reason.c_str());
      r.probes.push_back(p);
    }
    if (judged == 0 && !r.stopped && r.failed == 0)
      throw Error(spec.out + ": the round's probes ran but none left a completed summary.json");
  }
  if (channel)
    for (int rank = 1; rank < ranks; ++rank) channel->send(rank, {0, "finish", -1, ""});
  return r;
}

void run_range_worker(const RangeJobSpec& spec, RankChannel& channel) {
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const SweepRunOptions o = round_options(spec, channel.size());
  serve_sweep_rounds(channel, [&](const std::string& round) {
    run_sweep_worker(make_plan(read_sweep_text(round, round_file(spec)), cores), o, channel);
  });
}

}  // namespace screwdem
