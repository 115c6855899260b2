// The one CSV reader (RFC 4180) of ftcsim: runs.csv for groups and merge, and the reference CSV of trajectory
// type csv. Records are read one at a time through a buffer; quoted fields may hold commas, quotes and newlines.
#pragma once
#include <cstddef>
#include <cstdint>
#include <istream>
#include <string>
#include <string_view>
#include <vector>

namespace ftcsim::io {

struct CsvRecord {
  std::string text;                  // the record as written, without its final newline
  std::vector<std::string> value;    // each field, quotes removed and "" unescaped
  std::vector<std::size_t> begin;    // each field's first byte in `text`
  std::vector<std::size_t> end;      // one past each field's last byte in `text`
  std::uint64_t offset{0};           // byte offset of the record in the stream
  std::size_t line{0};               // 1-based line of the stream where the record begins
  bool terminated{true};             // false: the stream ended without the record's newline
  std::string_view raw(std::size_t i) const { return std::string_view(text).substr(begin[i], end[i] - begin[i]); }
};

class CsvReader {
 public:
  // comments: skip lines whose first non-blank character is '#' (the reference CSV), quotes and all.
  // max_record_bytes: a longer record throws InputError ("line N: ..."), before it fills memory.
  explicit CsvReader(std::istream& in, bool comments = false, std::size_t max_record_bytes = SIZE_MAX)
      : in_(in), comments_(comments), max_record_bytes_(max_record_bytes) {}
  // False at the end of the stream; an empty last line is no record.
  bool next(CsvRecord& r);
  // Continue at a record's offset and line (from an earlier next()).
  void seek(std::uint64_t offset, std::size_t line);

 private:
  int get();
  int peek();
  bool fill();
  std::istream& in_;
  bool comments_{false};
  std::size_t max_record_bytes_;
  std::vector<char> buf_ = std::vector<char>(kBufferBytes);
  std::size_t pos_{0}, len_{0};
  std::uint64_t offset_{0};
  std::size_t line_{1};
  static constexpr std::size_t kBufferBytes = std::size_t{1} << 16;
};

}  // namespace ftcsim::io
