// The reference CSV of trajectory type csv (docs/trajectories.md, "A reference from a CSV file").
#include <sys/stat.h>

#include <cctype>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string_view>

#include "ftcsim/core/constants.hpp"
#include "ftcsim/core/number_text.hpp"
#include "ftcsim/io/format/csv.hpp"
#include "ftcsim/io/format/error.hpp"
#include "ftcsim/io/format/text.hpp"
#include "ftcsim/io/format/sha256.hpp"
#include "ftcsim/io/format/scenario_io.hpp"

namespace ftcsim::io {

namespace {

// Column names, with their unit-suffixed forms; index = position in a row of t, x, y, psi, x_dot, y_dot, psi_dot.
struct ColumnName {
  std::string_view plain, with_unit, unit;
};
constexpr ColumnName kColumns[] = {{"t", "t_s", "s"},           {"x", "x_m", "m"},
                                   {"y", "y_m", "m"},           {"psi", "psi_rad", "rad"},
                                   {"x_dot", "x_dot_m_s", "m/s"}, {"y_dot", "y_dot_m_s", "m/s"},
                                   {"psi_dot", "psi_dot_rad_s", "rad/s"}};
constexpr const char* kAccepted = "t, x, y, psi, and optionally x_dot, y_dot, psi_dot (or t_s, x_m, y_m, psi_rad, "
                                  "x_dot_m_s, y_dot_m_s, psi_dot_rad_s)";

std::string_view trim(std::string_view v) {
  while (!v.empty() && (v.front() == ' ' || v.front() == '\t')) v.remove_prefix(1);
  while (!v.empty() && (v.back() == ' ' || v.back() == '\t' || v.back() == '\r')) v.remove_suffix(1);
  return v;
}

// Each field of a record, trimmed of blanks, with its 0-based byte column in the record.
std::vector<std::pair<std::string_view, std::size_t>> fields_of(const CsvRecord& r) {
  std::vector<std::pair<std::string_view, std::size_t>> out;
  for (std::size_t i = 0; i < r.value.size(); ++i) {
    const std::string_view raw = r.raw(i);
    std::size_t lead = 0;
    while (lead < raw.size() && (raw[lead] == ' ' || raw[lead] == '\t')) ++lead;
    out.emplace_back(trim(raw), r.begin[i] + lead);
  }
  return out;
}

}  // namespace

SampleTable read_reference_csv(const std::string& file, const std::string& relative_to) {
  namespace fs = std::filesystem;
  fs::path p(file);
  if (p.is_relative()) p = fs::path(relative_to).parent_path() / p;
  const std::string path = p.lexically_normal().string();
  auto fail = [&](std::size_t line, std::size_t col0, const std::string& problem, const std::string& got,
                  const std::string& expected) -> void {
    const std::string loc = line == 0 ? path : path + ":" + std::to_string(line) + ":" + std::to_string(col0 + 1);
    throw InputError(input_message(loc, "", problem, got, expected));
  };

  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) fail(0, 0, "cannot open the reference CSV", "no such file", "an existing CSV file");
  if (S_ISDIR(st.st_mode)) fail(0, 0, "is a directory", "a directory", "a CSV file");
  if (!S_ISREG(st.st_mode)) fail(0, 0, "is not a regular file", "a FIFO, socket or device", "a CSV file");
  if (static_cast<std::size_t>(st.st_size) > limits::kMaxReferenceFileBytes)
    fail(0, 0, "file too large", std::to_string(st.st_size) + " bytes",
         "at most " + std::to_string(limits::kMaxReferenceFileBytes) + " bytes");
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(0, 0, "cannot read file", "permission denied or unreadable", "a readable file");
  // Bounded while reading: a file that grows after the stat cannot exhaust memory.
  std::optional<std::string> read = read_at_most(in, limits::kMaxReferenceFileBytes);
  if (!read)
    fail(0, 0, "file too large", "more than " + std::to_string(limits::kMaxReferenceFileBytes) + " bytes",
         "at most " + std::to_string(limits::kMaxReferenceFileBytes) + " bytes");
  if (in.bad()) fail(0, 0, "cannot read file", "read error", "a readable file");
  const std::string text = std::move(*read);
  if (text.find('\0') != std::string::npos) fail(0, 0, "not a text file", "a NUL byte", "a CSV text file");

  SampleTable tb;
  tb.source = file;
  tb.source_sha256 = sha256_hex(text);
  std::vector<int> column_of;  // field index -> kColumns index
  int have_velocity = 0;
  double t_prev = 0;
  std::size_t t_prev_line = 0;
  std::istringstream stream(text);
  CsvReader reader(stream, true);
  CsvRecord rec;
  while (reader.next(rec)) {
    const std::size_t line_no = rec.line;
    const std::string_view body = trim(rec.text);
    if (body.empty()) continue;
    const auto fields = fields_of(rec);

    if (column_of.empty()) {  // the header
      bool seen[7] = {};
      for (const auto& [name_raw, col] : fields) {
        std::string_view name = name_raw;
        if (name.size() >= 2 && name.front() == '"' && name.back() == '"') name = name.substr(1, name.size() - 2);
        int found = -1;
        for (int c = 0; c < 7; ++c)
          if (name == kColumns[c].plain || name == kColumns[c].with_unit) found = c;
        if (found < 0) {
          const bool numeric = !name.empty() && (std::isdigit(static_cast<unsigned char>(name[0])) || name[0] == '-' ||
                                                 name[0] == '+' || name[0] == '.');
          std::string guess;
          if (!numeric)
            guess = closest(name, {"t", "x", "y", "psi", "x_dot", "y_dot", "psi_dot", "t_s", "x_m", "y_m", "psi_rad",
                                   "x_dot_m_s", "y_dot_m_s", "psi_dot_rad_s"});
          fail(line_no, col,
               numeric ? "the first row must be a header that names the columns"
                       : "unknown column" + (guess.empty() ? std::string() : "; did you mean '" + guess + "'?"),
               "'" + std::string(name) + "'", kAccepted);
        }
        if (seen[found]) fail(line_no, col, "column given twice", "'" + std::string(name) + "'", "each column once");
        seen[found] = true;
        column_of.push_back(found);
        if (found >= 4) ++have_velocity;
      }
      for (int c = 0; c < 4; ++c)
        if (!seen[c])
          fail(line_no, 0, "missing column '" + std::string(kColumns[c].plain) + "'", std::string(body), kAccepted);
      if (have_velocity != 0 && have_velocity != 3)
        fail(line_no, 0, "give all three velocity columns or none", std::string(body), "x_dot, y_dot and psi_dot together");
      continue;
    }

    if (fields.size() != column_of.size())
      fail(line_no, 0, "wrong number of fields", std::to_string(fields.size()),
           std::to_string(column_of.size()) + ", one per header column");
    if (tb.t_s.size() >= limits::kMaxReferenceRows)
      fail(line_no, 0, "too many rows", "more than " + std::to_string(limits::kMaxReferenceRows),
           "at most " + std::to_string(limits::kMaxReferenceRows) + " rows");
    double v[7] = {};
    for (std::size_t i = 0; i < fields.size(); ++i) {
      const auto& [f, col] = fields[i];
      const ColumnName& cn = kColumns[column_of[i]];
      const std::string what = "column " + std::string(cn.plain);
      std::string_view num = f;
      if (!num.empty() && num.front() == '+') num.remove_prefix(1);
      double out = 0;
      const auto r = std::from_chars(num.data(), num.data() + num.size(), out, std::chars_format::general);
      const std::string expected = "a finite number [" + std::string(cn.unit) + "]";
      if (f.empty()) fail(line_no, col, what + ": empty field", "nothing", expected);
      if (r.ec == std::errc::result_out_of_range) fail(line_no, col, what + ": number out of range", std::string(f), expected);
      if (r.ec != std::errc{} || r.ptr != num.data() + num.size())
        fail(line_no, col, what + ": not a number", "'" + std::string(f) + "'", expected);
      if (!std::isfinite(out)) fail(line_no, col, what + ": not finite", std::string(f), expected);
      v[column_of[i]] = out;
    }
    if (!tb.t_s.empty() && !(v[0] > t_prev)) {
      std::size_t tcol = 0;
      for (std::size_t i = 0; i < fields.size(); ++i)
        if (column_of[i] == 0) tcol = fields[i].second;
      fail(line_no, tcol, "column t: does not increase",
           format_number(v[0]) + " s after " + format_number(t_prev) + " s on line " + std::to_string(t_prev_line),
           "strictly increasing times");
    }
    t_prev = v[0];
    t_prev_line = line_no;
    tb.t_s.push_back(v[0]);
    tb.eta.emplace_back(v[1], v[2], v[3]);
    if (have_velocity) tb.eta_dot.emplace_back(v[4], v[5], v[6]);
    tb.source_line.push_back(static_cast<std::uint32_t>(line_no));
  }
  if (column_of.empty()) fail(0, 0, "no header and no rows", "an empty file", "a header line, then 2 or more rows");
  if (tb.t_s.size() < 2)
    fail(0, 0, "too few rows", std::to_string(tb.t_s.size()) + " row(s)", "2 or more rows after the header");
  return tb;
}

}  // namespace ftcsim::io
