#include "ftcsim/io/format/csv.hpp"

#include <cstdio>
#include <string>

#include "ftcsim/io/format/error.hpp"

namespace ftcsim::io {

bool CsvReader::next(CsvRecord& r) {
  r.text.clear();
  r.value.assign(1, std::string());
  r.begin.assign(1, 0);
  r.end.clear();
  r.offset = offset_;
  r.line = line_;
  r.terminated = true;
  bool quoted = false;
  for (;;) {
    // A run of ordinary characters at once, as the loop below would append each to the text and the field: up to
    // the next quote or newline, and outside quotes also the next comma (and '#', where comments are skipped).
    if (pos_ < len_) {
      const char *b = buf_.data() + pos_, *e = buf_.data() + len_, *q = b;
      if (quoted)
        while (q < e && *q != '"' && *q != '\n') ++q;
      else
        while (q < e && *q != ',' && *q != '"' && *q != '\n' && !(comments_ && *q == '#')) ++q;
      if (q > b) {
        r.text.append(b, q);
        r.value.back().append(b, q);
        pos_ += static_cast<std::size_t>(q - b);
        offset_ += static_cast<std::uint64_t>(q - b);
        if (r.text.size() > max_record_bytes_)
          throw InputError("line " + std::to_string(r.line) + ": a record longer than " + std::to_string(max_record_bytes_) +
                           " bytes");
      }
    }
    const int ch = get();
    if (ch == EOF) break;
    const char c = static_cast<char>(ch);
    if (comments_ && !quoted && c == '#' && r.text.find_first_not_of(" \t") == std::string::npos) {
      int skip;
      while ((skip = get()) != EOF && skip != '\n') {
      }
      if (skip == EOF) return false;
      ++line_;
      r.text.clear();
      r.value.assign(1, std::string());
      r.begin.assign(1, 0);
      r.offset = offset_;
      r.line = line_;
      continue;
    }
    if (c == '\n') ++line_;
    if (!quoted && c == '\n') {
      r.end.push_back(r.text.size());
      return true;
    }
    r.text += c;
    if (r.text.size() > max_record_bytes_)
      throw InputError("line " + std::to_string(r.line) + ": a record longer than " + std::to_string(max_record_bytes_) +
                       " bytes");
    if (quoted) {
      if (c == '"' && peek() == '"') {
        r.text += static_cast<char>(get());
        r.value.back() += '"';
      } else if (c == '"') {
        quoted = false;
      } else {
        r.value.back() += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      r.end.push_back(r.text.size() - 1);
      r.begin.push_back(r.text.size());
      r.value.emplace_back();
    } else {
      r.value.back() += c;
    }
  }
  if (r.text.empty() && r.value.size() == 1) return false;
  r.end.push_back(r.text.size());
  r.terminated = false;
  return true;
}

void CsvReader::seek(std::uint64_t offset, std::size_t line) {
  in_.clear();
  in_.seekg(static_cast<std::streamoff>(offset));
  offset_ = offset;
  line_ = line;
  pos_ = len_ = 0;
}

int CsvReader::get() {
  if (pos_ == len_ && !fill()) return EOF;
  ++offset_;
  return static_cast<unsigned char>(buf_[pos_++]);
}

int CsvReader::peek() {
  if (pos_ == len_ && !fill()) return EOF;
  return static_cast<unsigned char>(buf_[pos_]);
}

bool CsvReader::fill() {
  in_.read(buf_.data(), static_cast<std::streamsize>(buf_.size()));
  len_ = static_cast<std::size_t>(in_.gcount());
  pos_ = 0;
  return len_ > 0;
}

}  // namespace ftcsim::io
