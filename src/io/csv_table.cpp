#include "lpvimo/io/csv_table.hpp"

#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "lpvimo/core/error.hpp"

namespace lpvimo {

namespace {
std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return {};
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  std::istringstream ss(line);
  while (std::getline(ss, cell, ',')) out.push_back(trim(cell));
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}
}  // namespace

CsvTable CsvTable::read(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open CSV file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return parse(ss.str(), path);
}

CsvTable CsvTable::parse(const std::string& text, const std::string& source_name) {
  CsvTable t;
  t.source_ = source_name;
  std::istringstream in(text);
  std::string line;
  int line_no = 0;
  bool have_header = false;
  while (std::getline(in, line)) {
    ++line_no;
    const std::string trimmed = trim(line);
    if (trimmed.empty()) continue;
    if (!have_header) {
      if (trimmed[0] != '#') {
        throw InputError(source_name + ":" + std::to_string(line_no) +
                         ": expected a header line starting with '#'");
      }
      t.header_ = split(trimmed.substr(1));
      have_header = true;
      continue;
    }
    if (trimmed[0] == '#') {
      // A second '#' line is most likely a commented-out row: not skipped without a word.
      throw InputError(source_name + ":" + std::to_string(line_no) +
                       ": a '#' line after the header (only the first line may start with '#')");
    }
    std::vector<std::string> row = split(trimmed);
    if (row.size() != t.header_.size()) {
      throw InputError(source_name + ":" + std::to_string(line_no) + ": " +
                       std::to_string(row.size()) + " cells, the header has " +
                       std::to_string(t.header_.size()));
    }
    t.cells_.push_back(std::move(row));
    t.line_.push_back(line_no);
  }
  if (!have_header) throw InputError(source_name + ": empty CSV file (no header line)");
  return t;
}

std::string CsvTable::where(std::size_t row) const {
  return source_ + ":" + std::to_string(line_[row]);
}

const std::string& CsvTable::text(std::size_t row, std::size_t col) const {
  return cells_.at(row).at(col);
}

TimeNs CsvTable::stamp(std::size_t row) const {
  const std::string& s = text(row, 0);
  char* end = nullptr;
  errno = 0;
  const long long v = std::strtoll(s.c_str(), &end, 10);
  if (s.empty() || *end != '\0' || errno == ERANGE) {
    throw InputError(where(row) + ": timestamp '" + s + "' is not an integer in ns");
  }
  return static_cast<TimeNs>(v);
}

double CsvTable::number(std::size_t row, std::size_t col) const {
  const std::string& s = text(row, col);
  const std::optional<double> v = parse_finite_decimal(s);
  if (!v) {
    throw InputError(where(row) + ": column " + std::to_string(col + 1) + " ('" + header_.at(col) +
                     "') value '" + s + "' is not a finite decimal number");
  }
  return *v;
}

void CsvTable::require_cols(const std::vector<std::size_t>& accepted) const {
  for (std::size_t n : accepted) {
    if (cols() == n) return;
  }
  std::string list;
  for (std::size_t n : accepted) list += (list.empty() ? "" : " or ") + std::to_string(n);
  throw InputError(source_ + ": " + std::to_string(cols()) + " columns, expected " + list);
}

void CsvTable::require_increasing_stamps() const {
  for (std::size_t r = 1; r < rows(); ++r) {
    if (stamp(r) <= stamp(r - 1)) {
      throw InputError(where(r) + ": timestamp " + std::to_string(stamp(r)) +
                       " does not increase (previous " + std::to_string(stamp(r - 1)) + ")");
    }
  }
}

std::optional<double> parse_decimal(std::string_view text) {
  // std::from_chars takes no '+' and, unlike strtod, no hex, leading blanks or locale.
  if (!text.empty() && text.front() == '+') {
    text.remove_prefix(1);
    if (!text.empty() && (text.front() == '-' || text.front() == '+')) return std::nullopt;
  }
  double value = 0.0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || end != text.data() + text.size()) return std::nullopt;
  return value;
}

std::optional<double> parse_finite_decimal(std::string_view text) {
  const std::optional<double> value = parse_decimal(text);
  if (!value || !std::isfinite(*value)) return std::nullopt;
  return value;
}

void require_wxyz_quaternion_columns(const std::vector<std::string>& names, std::size_t first,
                                     const std::string& source) {
  if (names.size() < first + 4) return;
  std::string order;
  for (std::size_t k = first; k < first + 4; ++k) {
    const std::string name = trim(names[k].substr(0, names[k].find('[')));
    if (name.empty()) return;
    const char c = static_cast<char>(std::tolower(static_cast<unsigned char>(name.back())));
    const char before = name.size() > 1 ? name[name.size() - 2] : '_';
    if (std::string("wxyz").find(c) == std::string::npos ||
        (before != '_' && before != 'q' && before != 'Q')) {
      return;  // the names do not say which component they hold
    }
    order += c;
  }
  if (order != "wxyz") {
    throw InputError(source + ": the header names the quaternion columns " +
                     std::to_string(first + 1) + "-" + std::to_string(first + 4) +
                     " in the order " + order + "; they are read as w, x, y, z");
  }
}

}  // namespace lpvimo
