// A small reader for numeric CSV files (EuRoC/ASL style): one header line starting with '#',
// comma-separated cells, the first column an int64 timestamp in ns. Errors name file and line.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "lpvimo/core/time.hpp"

namespace lpvimo {

/// The cells of a CSV file as text, with the line number of each row for error messages.
class CsvTable {
 public:
  /// Reads `path`; throws InputError if it is missing, has no header or ragged rows.
  static CsvTable read(const std::string& path);
  /// Parses CSV text; `source_name` stands in for the file name in errors.
  static CsvTable parse(const std::string& text, const std::string& source_name);

  const std::string& source() const { return source_; }
  /// Header cells with the leading '#' and surrounding spaces removed.
  const std::vector<std::string>& header() const { return header_; }
  std::size_t rows() const { return cells_.size(); }
  std::size_t cols() const { return header_.size(); }

  /// Column 0 as a timestamp [ns] (an integer; a value with '.' or 'e' is an error).
  TimeNs stamp(std::size_t row) const;
  /// A finite number; throws InputError naming file, line and column otherwise.
  double number(std::size_t row, std::size_t col) const;
  /// The raw text of a cell (trimmed).
  const std::string& text(std::size_t row, std::size_t col) const;
  /// Throws InputError unless the table has exactly one of the accepted column counts.
  void require_cols(const std::vector<std::size_t>& accepted) const;
  /// Throws InputError unless the stamps strictly increase.
  void require_increasing_stamps() const;
  /// "file:line" of a row.
  std::string where(std::size_t row) const;

 private:
  std::string source_;
  std::vector<std::string> header_;
  std::vector<std::vector<std::string>> cells_;
  std::vector<int> line_;
};

/// A finite decimal number (`-1.5`, `+2`, `3e-4`), read locale-free and correctly rounded;
/// nullopt for anything else: empty, hex (`0x14`), `inf`, `nan`, blanks or trailing characters.
std::optional<double> parse_finite_decimal(std::string_view text);

/// The same, and also `inf`, `-inf` and `nan` in any case (what PCL writes for a point without
/// a return): for values that may be marked invalid.
std::optional<double> parse_decimal(std::string_view text);

/// Column names, as in a header: `names[first] … names[first + 3]` hold a quaternion, read in the
/// order w, x, y, z. Where all four name their component (`q_RS_w []`, `qx`: the last letter
/// before the unit, after '_' or 'q') in another order, e.g. x, y, z, w, throws InputError
/// naming `source`: the rotation would be misread. Names that say nothing are accepted.
void require_wxyz_quaternion_columns(const std::vector<std::string>& names, std::size_t first,
                                     const std::string& source);

}  // namespace lpvimo
