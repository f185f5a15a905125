#ifndef SEXTANT_PLANNER_PDDL_LEXER_H_
#define SEXTANT_PLANNER_PDDL_LEXER_H_

// Tokens of PDDL text with their line:col. Symbols are lower-cased here, once, so that every
// later stage compares names case-insensitively for free. Comments (';' to the end of the line)
// are skipped wherever they appear.

#include <string>
#include <string_view>

#include "absl/status/status.h"
#include "absl/status/statusor.h"

namespace sextant::planner::pddl {

struct Location {
  int line = 1;  // 1-based
  int col = 1;   // 1-based, in bytes
};

// "file:line:col"
std::string FormatLocation(std::string_view file, Location loc);
// InvalidArgument "file:line:col: message".
absl::Status ErrorAt(std::string_view file, Location loc, std::string_view message);
// Unimplemented "file:line:col: unsupported feature: what (Sextant reads the PDDL subset ...)".
absl::Status UnsupportedAt(std::string_view file, Location loc, std::string_view feature);

enum class TokenKind { kOpen, kClose, kSymbol, kEnd };

struct Token {
  TokenKind kind = TokenKind::kEnd;
  std::string text;  // lower-case symbol text for kSymbol
  Location loc;
};

class Lexer {
 public:
  Lexer(std::string_view text, std::string_view file) : text_(text), file_(file) {}

  // The next token, kEnd at the end of input, or an error for a byte that cannot start a token.
  absl::StatusOr<Token> Next();

 private:
  void Advance();

  std::string_view text_;
  std::string_view file_;
  size_t pos_ = 0;
  Location loc_;
};

}  // namespace sextant::planner::pddl

#endif  // SEXTANT_PLANNER_PDDL_LEXER_H_
