#pragma once
// Number formatting for CSV output.

namespace trackdyn::io {

// Writes `v` with 7 significant digits (trailing zeros dropped, no exponent in [1e-4, 1e15)) at `out`
// (room for 32 characters) and returns the end. NaN writes nothing (an empty cell: "not defined").
char* format_number7(double v, char* out);

}  // namespace trackdyn::io
