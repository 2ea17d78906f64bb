// libFuzzer target: scenario text -> prepared model -> a short run, for every transient model and every
// contact model. The text is a scenario file as a user writes it (seeds: examples/scenarios; relative
// file names resolve against that folder). A planar scenario is prepared once per contact model
// (track_module, bristle, shear_cells, soft_soil: `contact.model=NAME`, with a soil for soft_soil when the
// scenario names none); a ride scenario as it is. Each prepared model runs for at most 0.25 s of
// simulated time, 4000 steps and 0.5 s of wall time.
//
// Every input must end in a ConfigError (bad input), an `impossible` status, or a result whose status is
// a verdict or an integrator failure; a run that completes (or ends unstable) must have a finite final
// state and finite summary values. Anything else (another exception, a crash, a sanitizer report, a
// hang, a non-finite "result") is a finding.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "trackdyn/analysis/run.hpp"
#include "trackdyn/core/error.hpp"
#include "trackdyn/io/document.hpp"
#include "trackdyn/scenarios/registry.hpp"

#ifndef TRACKDYN_FUZZ_SCENARIO_DIR
#error "TRACKDYN_FUZZ_SCENARIO_DIR (the examples/scenarios folder) must be defined"
#endif

namespace {
using namespace trackdyn;

[[noreturn]] void fail(const std::string& what) {
  std::fprintf(stderr, "scenario run fuzz: %s\n", what.c_str());
  std::abort();
}

void run_briefly(const analysis::ModelEntry& model, const io::Document& doc, const std::vector<std::string>& overrides) {
  analysis::PreparedScenario prep;
  try {
    prep = analysis::prepare_scenario(model, doc, overrides, {.record_inputs = false});
  } catch (const ConfigError&) {
    return;  // the expected answer to bad input
  }
  if (!prep.impossible.empty()) return;  // a physical status (exit 3): nothing to run
  auto& s = prep.setup;
  s.duration_s = std::min(s.duration_s, 0.25);
  s.output_interval_s = std::max(s.output_interval_s, 0.01);
  s.integrator.max_steps = std::min(s.integrator.max_steps, 4000);
  s.integrator.max_wall_time_s = std::min(s.integrator.max_wall_time_s, 0.5);
  s.integrator.fixed_step_s = std::max(s.integrator.fixed_step_s, s.duration_s / 4000.0);
  analysis::RunOutcome out;
  // The model's memory maps where the run ended (the rut map): finite, within their declared size.
  const auto maps = prep.model->memory_maps();
  sim::Snapshots at_end;
  at_end.at_end = [&](const sim::ModelData& d) {
    for (std::size_t k = 0; k < maps.size(); ++k) {
      const auto rows = prep.model->memory_map(k, d);
      if (rows.size() % maps[k].columns.size() != 0) fail("a memory map with a partial row");
      if (rows.size() / maps[k].columns.size() > maps[k].max_rows) fail("a memory map beyond its declared size");
      for (const double v : rows)
        if (!std::isfinite(v)) fail("non-finite value in memory map " + maps[k].name);
    }
  };
  try {
    out = analysis::run_prepared(prep, {}, {}, at_end);
  } catch (const ConfigError&) {
    return;  // refused before starting (a fixed step beyond the stability limit, a budget)
  }
  const auto& r = out.result;
  if (r.status == sim::Status::IntegratorFailed) {
    if (r.message.empty()) fail("an integrator failure without a message");
    return;
  }
  if (!std::isfinite(r.t_end)) fail("non-finite end time");
  for (const double v : r.final_state)
    if (!std::isfinite(v)) fail(std::string("non-finite final state with status ") + sim::to_string(r.status));
  for (const auto& v : out.summary)
    if (v.value && !std::isfinite(*v.value)) fail("non-finite summary value " + v.name);
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const auto doc = io::Document::in_memory(text, "fuzz.yaml", TRACKDYN_FUZZ_SCENARIO_DIR);
  const analysis::ModelEntry* model = nullptr;
  try {
    model = &analysis::scenario_model(doc);
  } catch (const ConfigError&) {
    return 0;
  }
  if (model->name != "planar") {
    run_briefly(*model, doc, {});
    return 0;
  }
  const bool names_soil = text.find("soil:") != std::string::npos;
  for (const auto& contact : analysis::contact_models()) {
    std::vector<std::string> overrides{"contact.model=" + std::string(contact.name)};
    if (contact.needs_soil && !names_soil) overrides.push_back("soil=../soils/lete_sand.yaml");
    run_briefly(*model, doc, overrides);
  }
  return 0;
}
