#pragma once
/// @file Line-oriented reading shared by the CVRPLIB and Solomon parsers: text in memory (read from a
/// file by core::io::readInputFile, which checks its size first, or given by a fuzzer), every error
/// naming the source and the line and quoting at most a short excerpt of the offending text
/// (core::excerpt).

#include <sstream>
#include <string>

#include "core/error.hpp"

namespace gmaponet::logistics {

/// `s` without leading and trailing blanks (spaces, tabs, carriage returns).
std::string trimmed(const std::string& s);

/// Reads text line by line, counting lines for messages.
class LineReader {
 public:
  /// `source` names the text in errors (a file path, or "command line").
  LineReader(const std::string& text, std::string source);
  /// Next line, trimmed; false at the end of the text.
  bool next(std::string& line);
  int lineNumber() const { return line_; }
  const std::string& source() const { return source_; }
  /// Throws core::InputError "<source>: line N: <problem>".
  [[noreturn]] void fail(const std::string& problem) const;

 private:
  std::string source_;
  std::istringstream in_;
  int line_ = 0;
};

}  // namespace gmaponet::logistics
