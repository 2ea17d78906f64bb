#pragma once
// CSV output of a model's declared outputs: the number format and the table writer that the CLI
// (`trackdyn run --out`) and the benchmarks share.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "trackdyn/core/model.hpp"

namespace trackdyn::io {

// Writes `v` with 7 significant digits at `out` (room for 32 characters) and returns the end. The
// digits are those printf("%.7g") prints (correctly rounded, ties to even), except in one case: v is
// scaled by an exact power of ten to a 7-digit number in double precision, and when that product lands
// exactly halfway between two integers although the exact product does not, the last digit may be one
// unit off (practically never for computed values; decimal literals of 8 digits ending in 5 can hit
// it). Parsed back, the text is within half a unit in the 7th digit of v (relative error <= 5e-7; in
// that case a few parts in 10^16 more). The notation differs from %.7g: trailing zeros are dropped and
// there is no exponent for |v| in [1e-4, 1e15) (123456789 -> "123456800", 0.00012 -> "0.00012");
// outside that range, zero and infinities are written as std::to_chars(general, 7) writes them
// ("1.5e-05", "-0", "inf"). NaN writes nothing (an empty cell: "not defined here").
char* format_number7(double v, char* out);

// Writes `v` (0 <= v < 1e9) with exactly 6 decimals ("0.010000") at `out` (room for 32 characters) and
// returns the end: the digits of std::to_chars(fixed, 6), with the same one-unit caveat as above. Other
// values go through std::to_chars(fixed, 6) too; |v| >= 1e20 and NaN, which would not fit, through the
// shortest std::to_chars.
char* format_fixed6(double v, char* out);

// A table of numbers as CSV text: the header of the columns' names, then one line per
// columns.size() values of `rows` (format_number7). A model's memory maps are written with it.
std::string table_csv(const VariableList& columns, std::span<const double> rows);

// A CSV table of a model's declared outputs: the header "t_s,<output names>" and one row per output
// instant: the time (format_fixed6), then each output (format_number7; outputs with unit "mode" are
// written as the model's mode name). Rows accumulate in memory; a stream takes text() and clear()s
// whenever full(), so memory stays flat however long the run (the buffer is allocated once).
class OutputCsv {
 public:
  explicit OutputCsv(const sim::Model& model, std::size_t chunk_bytes = 1 << 14);
  // Only the outputs `columns` (indices into model.output_variables(), in that order) after t_s.
  OutputCsv(const sim::Model& model, std::vector<std::size_t> columns, std::size_t chunk_bytes = 1 << 14);
  // The declared outputs written after t_s, in order.
  VariableList variables() const;
  std::string header() const;
  // Output instants `interval_s` apart (0: every step): t_s gets enough decimals that the instants stay
  // distinct in the text (6, as format_fixed6, down to 1e-5 s; then two more than the interval's).
  void set_time_resolution(double interval_s);
  // Appends one row; y.size() == model.output_variables().size() (with columns: only those are read).
  void add_row(double t, std::span<const double> y);
  std::string_view text() const { return {buf_.get(), size_}; }
  std::size_t size() const { return size_; }
  bool full() const { return size_ >= chunk_; }
  void clear() {
    size_ = 0;
    memo_valid_ = false;  // the previous row's text is gone
  }

 private:
  char* reserve(std::size_t extra);  // room for `extra` more characters; returns the end of the text
  char* put_cell(std::size_t k, double v, char* p);
  // Per column: the previous row's value (its bits) and where its text is in the buffer.
  struct Memo {
    std::uint64_t bits = 0;
    std::uint32_t offset = 0, length = 0;
  };
  std::vector<Memo> memo_;
  bool memo_valid_ = false;
  const sim::Model& model_;
  std::vector<std::size_t> columns_;       // the outputs written (empty: all)
  std::vector<double> picked_;             // a row's values of columns_
  std::vector<std::size_t> mode_columns_;  // positions in the row of outputs with unit "mode"
  std::unique_ptr<char[]> buf_;
  std::size_t chunk_, size_ = 0, capacity_ = 0;
  int time_decimals_ = 6;
};

}  // namespace trackdyn::io
