// `trackdyn study classic-divergence SCENARIO`: the shear_cells contact's classic contact-time
// formulation (t = distance / belt speed) against its transport formulation as the belt speed goes to
// zero: force, shear displacement and slip stiffness of one track (docs/shear_cells.md, sec. 7).
#include "shear_cells_study.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "cli_checks.hpp"
#include "cli_common.hpp"
#include "trackdyn/scenarios/registry.hpp"
#include "trackdyn/contact/shear_cells.hpp"
#include "trackdyn/core/error.hpp"
#include "trackdyn/analysis/cell_maps.hpp"

namespace trackdyn::cli {

namespace {
struct Options {
  std::string scenario, out_dir;
  std::vector<std::string> sets;
  std::string belt_speeds = "10,3,1,0.3,0.1,0.03,0.01,0.003,0.001,0.0003,0.0001,0.00003,0.00001";
  double slide_speed_mps = 0.001, duration_s = 1.0;
  bool plot = false, quiet = false;
};

int run(const Options& o) {
  const auto speeds = parse_values(o.belt_speeds, "--belt-speeds", kDefaultMaxCases, "give fewer belt speeds", "belt speeds");
  for (double v : speeds)
    if (!(v > 0.0)) throw UsageError(fmt::format("option --belt-speeds: expected speeds > 0 m/s, got {:g}", v));
  if (o.plot && o.out_dir.empty()) throw UsageError("--plot needs --out DIR");
  const auto prep = analysis::prepare_scenario(o.scenario, o.sets);
  const auto* planar = dynamic_cast<const dynamics::PlanarModel*>(prep.model.get());
  if (!planar)
    throw ConfigError(o.scenario, "model",
                      fmt::format("the classic-divergence study needs the planar model with contact.model: shear_cells, "
                                  "this scenario's model is '{}'",
                                  prep.model->name()));
  const auto& m = planar->vehicle();
  if (!dynamic_cast<const contact::ShearCellsContact*>(m.contact.get()))
    throw ConfigError(o.scenario, "contact.model",
                      fmt::format("the classic-divergence study needs contact.model: shear_cells, this scenario's "
                                  "contact model is '{}'",
                                  m.contact->name()));
  const auto& c = dynamic_cast<const contact::ShearCellsContact&>(*m.contact);
  contact::ShearCellsParams p = c.params();
  p.formulation = contact::ShearFormulation::Transport;
  const contact::ShearCellsContact transport(c.geometry(), c.layout(), p);
  // One track's static share of the weight (level ground), at the CoG position.
  const contact::TrackLoad load{0.5 * m.mass_kg * m.gravity_mps2 * std::cos(m.slope_rad), m.cog_x_m, 0.0};
  // The work, known before it starts (the transport states' RK4 steps times the cells).
  const double cells = static_cast<double>(transport.cell_count());
  const double work = contact::belt_speed_study_cell_updates(transport, o.slide_speed_mps, o.duration_s, speeds);
  if (!(work <= contact::kMaxBeltStudyCellUpdates))
    throw UsageError(fmt::format("options --time {:g} s, --slide-speed {:g} m/s: the transport formulation needs about {} "
                                 "integration steps of {:g} cells over these belt speeds, above the limit of {:g} cell "
                                 "updates: use a shorter --time, a lower --slide-speed or lower --belt-speeds",
                                 o.duration_s, o.slide_speed_mps, count_text(work / cells), cells,
                                 contact::kMaxBeltStudyCellUpdates));
  if (!o.out_dir.empty()) check_output_folder(o.out_dir);
  const auto rows = contact::belt_speed_study(transport, load, o.slide_speed_mps, o.duration_s, speeds);
  const double muW = c.geometry().mu_longitudinal * load.normal_load_N;
  if (!o.quiet) {
    fmt::print("classic vs transport shear formulation, one track, load {:.0f} N, K = {:g} m, sliding {:g} m/s for {:g} s\n",
               load.normal_load_N, p.shear_modulus_m, o.slide_speed_mps, o.duration_s);
    fmt::print("{:>12} {:>12} {:>12} {:>12} {:>11} {:>11} {:>14} {:>14}\n", "V_t [m/s]", "t_c [s]", "j clas [m]",
               "j tran [m]", "F clas/muW", "F tran/muW", "k clas [N s/m]", "k tran [N s/m]");
  }
  std::string csv =
      "belt_speed_mps,contact_time_s,slid_distance_m,classic_shear_m,transport_shear_m,classic_force_N,"
      "transport_force_N,steady_force_N,classic_stiffness_Nspm,transport_stiffness_Nspm,mu_load_N\n";
  for (const auto& r : rows) {
    if (!o.quiet)
      fmt::print("{:>12.4g} {:>12.4g} {:>12.4g} {:>12.4g} {:>11.4f} {:>11.4f} {:>14.4g} {:>14.4g}\n", r.belt_speed_mps,
                 r.contact_time_s, r.classic_shear_m, r.transport_shear_m, r.classic_force_N / muW,
                 r.transport_force_N / muW, r.classic_stiffness_Nspm, r.transport_stiffness_Nspm);
    csv += fmt::format("{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g}\n", r.belt_speed_mps,
                       r.contact_time_s, r.slid_distance_m, r.classic_shear_m, r.transport_shear_m, r.classic_force_N,
                       r.transport_force_N, r.steady_force_N, r.classic_stiffness_Nspm, r.transport_stiffness_Nspm, muW);
  }
  if (!o.out_dir.empty()) {  // the folder is made once everything has been computed
    const OutputDir out(o.out_dir);
    out.write("classic_divergence.csv", csv);
    if (o.plot && run_plot("classic_divergence", {o.out_dir}) != 0) return kPlotFailed;
  }
  return kOk;
}
}  // namespace

void add_shear_cells_study(CLI::App& app, int& exit_code) {
  auto* study = app.get_subcommand("study");
  auto o = std::make_shared<Options>();
  auto* cmd = study->add_subcommand(
      "classic-divergence",
      "shear_cells contact: classic contact-time formula vs transport formulation as the belt speed goes to zero");
  cmd->add_option("scenario", o->scenario, "scenario YAML with contact.model: shear_cells (vehicle, K, grid)")->required();
  cmd->add_option("--belt-speeds", o->belt_speeds, "belt speeds in m/s (list; > 0)");
  cmd->add_option("--slide-speed", o->slide_speed_mps, "longitudinal sliding speed of the track over the ground, m/s")
      ->check(finite_number(0.0, 1000.0, true, "m/s"));
  cmd->add_option("--time", o->duration_s, "how long the track has been sliding, s")
      ->check(finite_number(0.0, 1e6, true, "s"));
  cmd->add_option("--set", o->sets, "override a scenario parameter");
  cmd->add_option("--out", o->out_dir, "write classic_divergence.csv here");
  cmd->add_flag("--plot", o->plot, "also write classic_divergence.png (needs --out)");
  cmd->add_flag("--quiet,-q", o->quiet, "no table on stdout");
  cmd->callback([o, &exit_code] { exit_code = run(*o); });
}

}  // namespace trackdyn::cli
