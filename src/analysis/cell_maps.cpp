#include "trackdyn/analysis/cell_maps.hpp"

#include <fmt/format.h>

#include "trackdyn/core/error.hpp"
#include "trackdyn/io/csv_format.hpp"

namespace trackdyn::dynamics {

const VariableList& cell_map_columns() {
  static const VariableList columns = {
      {"track", "name", "left or right track"},
      {"shoe", "-", "track shoe of the contact, 1 = rearmost"},
      {"cell", "-", "cell of the shoe, 1 .. cells_along x cells_across (along index x cells_across + across index + 1)"},
      {"x_m", "m", "cell centre along the track from the contact centre, + forward"},
      {"y_m", "m", "cell centre across the track from the track's centre-line, + left"},
      {"jx_m", "m", "shear displacement along x (equivalent j = -K ln(1 - abs(s)) s / abs(s) of the shear state s)"},
      {"jy_m", "m", "shear displacement along y"},
      {"pressure_Pa", "Pa", "normal pressure on the cell (its road wheel's load over the cells it supports)"},
      {"tau_x_Pa", "Pa", "shear stress of the ground on the track along x"},
      {"tau_y_Pa", "Pa", "shear stress of the ground on the track along y"},
  };
  return columns;
}

const PlanarModel& cell_map_model(const sim::Model& model) {
  const auto* planar = dynamic_cast<const PlanarModel*>(&model);
  if (!planar)
    throw ConfigError({}, "model",
                      fmt::format("cell maps need the planar model with contact.model: shear_cells, the scenario's model "
                                  "is '{}'",
                                  model.name()));
  if (!dynamic_cast<const contact::ShearCellsContact*>(planar->vehicle().contact.get()))
    throw ConfigError({}, "contact.model",
                      fmt::format("cell maps need contact.model: shear_cells, the scenario's contact model is '{}'",
                                  planar->vehicle().contact->name()));
  return *planar;
}

std::vector<CellMapRow> cell_map(const PlanarModel& m, double t, std::span<const double> x, int mode) {
  const auto& c = dynamic_cast<const contact::ShearCellsContact&>(*cell_map_model(m).vehicle().contact);
  const PlanarSnapshot snap = m.snapshot(t, x, mode);
  const auto kinematics = track_kinematics(m.vehicle(), snap.hull, snap.drive.belt_speed_mps);
  const contact::TrackLoad loads[2] = {{snap.eval.load_left_N, snap.eval.load_centre_x_m, 0.0},
                                       {snap.eval.load_right_N, snap.eval.load_centre_right_x_m, 0.0}};
  const Slice slices[2] = {m.contact_slice_left(), m.contact_slice_right()};
  const std::size_t nx = c.cells_x(), ny = c.cells_y(), along = static_cast<std::size_t>(c.params().cells_along);
  std::vector<contact::CellDiagnostics> cells(c.cell_count());
  std::vector<CellMapRow> rows;
  rows.reserve(2 * c.cell_count());
  for (int side = 0; side < 2; ++side) {
    c.cells(kinematics[side], loads[side], x.subspan(slices[side].offset, slices[side].size), cells);
    for (std::size_t ix = 0; ix < nx; ++ix)
      for (std::size_t iy = 0; iy < ny; ++iy) {
        CellMapRow r;
        r.track = side;
        r.shoe = static_cast<int>(ix / along) + 1;
        r.cell = static_cast<int>((ix % along) * ny + iy) + 1;
        r.d = cells[iy * nx + ix];
        rows.push_back(r);
      }
  }
  return rows;
}

std::string cell_map_csv(const std::vector<CellMapRow>& rows) {
  fmt::memory_buffer b;
  const auto& columns = cell_map_columns();
  for (std::size_t k = 0; k < columns.size(); ++k) fmt::format_to(std::back_inserter(b), "{}{}", k ? "," : "", columns[k].name);
  b.push_back('\n');
  char tmp[40];
  auto number = [&](double v) {
    b.push_back(',');
    b.append(tmp, io::format_number7(v, tmp));
  };
  for (const auto& r : rows) {
    fmt::format_to(std::back_inserter(b), "{},{},{}", r.track == 0 ? "left" : "right", r.shoe, r.cell);
    for (double v : {r.d.x_m, r.d.y_m, r.d.shear_x_m, r.d.shear_y_m, r.d.pressure_Pa, r.d.stress_x_Pa, r.d.stress_y_Pa})
      number(v);
    b.push_back('\n');
  }
  return fmt::to_string(b);
}

}  // namespace trackdyn::dynamics
