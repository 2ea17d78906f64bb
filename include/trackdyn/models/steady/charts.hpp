#pragma once
// The universal non-dimensional charts of the RMCS method (Purdy & Wormell 2004, Figs. 2, 4, 5, 6) as data.
#include <vector>

namespace trackdyn::steady {

using ChartRow = std::vector<double>;

struct Charts {
  std::vector<ChartRow> track;         // Fig. 2: X', beta(X'), M'(X')
  std::vector<ChartRow> track_forces;  // Fig. 4: C/L, X'e, X'i, X'o over the steerable range
  std::vector<ChartRow> level_ground;  // Fig. 5: C/L, |X'| and beta at X'e = 0
  std::vector<ChartRow> limit;         // Fig. 6: C/L, largest steerable X'e
};

Charts make_charts();

}  // namespace trackdyn::steady
