#pragma once
/// \file formula_lexer.hpp
/// Private tokenizer of the mission formula syntax (docs/design.md §4), used by formula_parser.cpp.
#include <string_view>

namespace mitl::detail {

enum class Tok {
  End,
  Ident,       ///< [A-Za-z_][A-Za-z0-9_]* that is not one of the keyword cases below
  Number,      ///< digits, optionally '.' digits
  LParen,
  RParen,
  LBracket,
  RBracket,
  Comma,
  Dot,
  At,
  Minus,       ///< a '-' that does not start "->"
  Not,         ///< ! ¬
  And,         ///< & ∧
  Or,          ///< | ∨
  Implies,     ///< -> →
  Eventually,  ///< F (only when followed by '['), <> ◇
  Always,      ///< G (only when followed by '['), [] □
  Until,       ///< U (only when followed by '[')
  True,        ///< "true" not followed by '@'
  False,       ///< "false" not followed by '@'
  Infinity,    ///< the sign U+221E; the word "inf" lexes as Ident (it may name a robot or cell)
  Invalid,     ///< a byte (or UTF-8 sequence) that starts no token
};

/// One token: its kind and its byte range [begin, end) in the text.
struct Token {
  Tok kind = Tok::End;
  int begin = 0;
  int end = 0;
  std::string_view text;
  /// Whether the text is an identifier (F, G, U, true, false lex as keywords but are still
  /// valid robot, region and cell names).
  [[nodiscard]] bool is_word() const;
};

/// Tokenizes on demand. Whether F, G, U, true, false are keywords depends on the next
/// non-blank character, so the lexer looks ahead; everything else is context-free.
class Lexer {
 public:
  /// `text` must outlive the lexer and be shorter than INT_MAX bytes.
  explicit Lexer(std::string_view text) : text_(text) {}

  /// The next token without consuming it.
  [[nodiscard]] Token peek() const { return lex(pos_); }
  /// The next token, consumed.
  Token next() {
    Token t = lex(pos_);
    // End is not consumed, so position() stays just past the last real token.
    if (t.kind != Tok::End) pos_ = t.end;
    return t;
  }
  /// Byte offset just past the last consumed token.
  [[nodiscard]] int position() const { return pos_; }

 private:
  [[nodiscard]] Token lex(int from) const;
  [[nodiscard]] int skip_blanks(int from) const;
  [[nodiscard]] Token word(int begin) const;
  [[nodiscard]] Token number(int begin) const;

  std::string_view text_;
  int pos_ = 0;
};

/// Human-readable rendering of a token for messages: "'&'", "end of input".
std::string_view describe(const Token& t);

}  // namespace mitl::detail
