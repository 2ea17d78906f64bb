#pragma once
// Shear-displacement and shear-stress maps over the contact patches of a planar vehicle whose contact
// model is shear_cells: every cell of both tracks at one instant (`trackdyn run --cell-maps`; the model
// and the columns: docs/shear_cells.md).
#include <span>
#include <string>
#include <vector>

#include "trackdyn/contact/shear_cells.hpp"
#include "trackdyn/core/variables.hpp"
#include "trackdyn/models/planar/planar_model.hpp"

namespace trackdyn::dynamics {

// The columns of a cell map, in order (name with unit, unit, meaning): the CSV header, the summary's
// column list and the docs' table are all made from this one list.
const VariableList& cell_map_columns();

// The planar model and its shear_cells contact behind a built model; ConfigError naming `model` or
// `contact.model` (and what is in use) when the model cannot give cell maps.
const PlanarModel& cell_map_model(const sim::Model& model);

// One cell of one track at one instant.
struct CellMapRow {
  int track = 0;     // 0 left, 1 right
  int shoe = 0;      // 1 = the rearmost shoe of the contact
  int cell = 0;      // 1 .. cells per shoe: (along index) x cells_across + (across index) + 1
  contact::CellDiagnostics d;
};

// Both tracks' cells at (t, x, mode) of `m` (whose contact must be shear_cells: see cell_map_model).
std::vector<CellMapRow> cell_map(const PlanarModel& m, double t, std::span<const double> x, int mode);

// The map as CSV text: a header of cell_map_columns() names, one row per cell, numbers to 7 digits.
std::string cell_map_csv(const std::vector<CellMapRow>& rows);

}  // namespace trackdyn::dynamics
