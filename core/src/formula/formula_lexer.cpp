#include "formula_lexer.hpp"

#include <array>
#include <cstddef>

namespace mitl::detail {

namespace {

bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v'; }
bool is_digit(char c) { return c >= '0' && c <= '9'; }
bool is_word_start(char c) { return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || c == '_'; }
bool is_word_char(char c) { return is_word_start(c) || is_digit(c); }

struct Alias {
  std::string_view utf8;
  Tok kind;
};

// Unicode spellings of the operators and of infinity (UTF-8 bytes written out so the source
// stays ASCII).
constexpr std::array<Alias, 7> kUnicode = {{
    {"\xC2\xAC", Tok::Not},          // ¬ U+00AC
    {"\xE2\x88\xA7", Tok::And},      // ∧ U+2227
    {"\xE2\x88\xA8", Tok::Or},       // ∨ U+2228
    {"\xE2\x86\x92", Tok::Implies},  // → U+2192
    {"\xE2\x97\x87", Tok::Eventually},  // ◇ U+25C7
    {"\xE2\x96\xA1", Tok::Always},      // □ U+25A1
    {"\xE2\x88\x9E", Tok::Infinity},    // ∞ U+221E (an interval's upper bound)
}};

// Length of the (possibly malformed) UTF-8 sequence starting at text[i], at least 1, so an
// unknown character is reported as one caret span rather than as stray continuation bytes.
int utf8_length(std::string_view text, std::size_t i) {
  const auto lead = static_cast<unsigned char>(text[i]);
  int want = 1;
  if (lead >= 0xF0 && lead <= 0xF4) {
    want = 4;
  } else if (lead >= 0xE0) {
    want = 3;
  } else if (lead >= 0xC2 && lead < 0xE0) {
    want = 2;
  }
  int n = 1;
  while (n < want && i + static_cast<std::size_t>(n) < text.size() &&
         (static_cast<unsigned char>(text[i + static_cast<std::size_t>(n)]) & 0xC0) == 0x80)
    ++n;
  return n;
}

}  // namespace

bool Token::is_word() const { return !text.empty() && is_word_start(text.front()); }

std::string_view describe(const Token& t) {
  if (t.kind == Tok::End) return "end of input";
  return t.text;
}

int Lexer::skip_blanks(int from) const {
  auto i = static_cast<std::size_t>(from);
  while (i < text_.size() && is_blank(text_[i])) ++i;
  return static_cast<int>(i);
}

Token Lexer::word(int begin) const {
  auto i = static_cast<std::size_t>(begin);
  while (i < text_.size() && is_word_char(text_[i])) ++i;
  const auto end = static_cast<int>(i);
  const std::string_view w = text_.substr(static_cast<std::size_t>(begin), i - static_cast<std::size_t>(begin));
  const auto after = static_cast<std::size_t>(skip_blanks(end));
  const char next = after < text_.size() ? text_[after] : '\0';
  Tok kind = Tok::Ident;
  // F, G, U are operators only before an interval, so "F@(1,2)" is an atom of robot F.
  if (next == '[') {
    if (w == "F") kind = Tok::Eventually;
    if (w == "G") kind = Tok::Always;
    if (w == "U") kind = Tok::Until;
  } else if (next != '@') {
    if (w == "true") kind = Tok::True;
    if (w == "false") kind = Tok::False;
  }
  return {kind, begin, end, w};
}

Token Lexer::number(int begin) const {
  auto i = static_cast<std::size_t>(begin);
  while (i < text_.size() && is_digit(text_[i])) ++i;
  // A '.' belongs to the number only when digits follow; "W1.13" lexes as W1 . 13.
  if (i + 1 < text_.size() && text_[i] == '.' && is_digit(text_[i + 1])) {
    ++i;
    while (i < text_.size() && is_digit(text_[i])) ++i;
  }
  return {Tok::Number, begin, static_cast<int>(i),
          text_.substr(static_cast<std::size_t>(begin), i - static_cast<std::size_t>(begin))};
}

Token Lexer::lex(int from) const {
  const int begin = skip_blanks(from);
  const auto b = static_cast<std::size_t>(begin);
  if (b >= text_.size()) return {Tok::End, begin, begin, {}};
  const char c = text_[b];
  auto tok = [&](Tok kind, int len) {
    return Token{kind, begin, begin + len, text_.substr(b, static_cast<std::size_t>(len))};
  };
  const char c2 = b + 1 < text_.size() ? text_[b + 1] : '\0';
  if (is_word_start(c)) return word(begin);
  if (is_digit(c)) return number(begin);
  switch (c) {
    case '(': return tok(Tok::LParen, 1);
    case ')': return tok(Tok::RParen, 1);
    case '[': return c2 == ']' ? tok(Tok::Always, 2) : tok(Tok::LBracket, 1);
    case ']': return tok(Tok::RBracket, 1);
    case ',': return tok(Tok::Comma, 1);
    case '.': return tok(Tok::Dot, 1);
    case '@': return tok(Tok::At, 1);
    case '!': return tok(Tok::Not, 1);
    case '&': return tok(Tok::And, 1);
    case '|': return tok(Tok::Or, 1);
    case '-': return c2 == '>' ? tok(Tok::Implies, 2) : tok(Tok::Minus, 1);
    case '<':
      if (c2 == '>') return tok(Tok::Eventually, 2);
      break;
    default: break;
  }
  for (const auto& a : kUnicode)
    if (text_.substr(b, a.utf8.size()) == a.utf8) return tok(a.kind, static_cast<int>(a.utf8.size()));
  return tok(Tok::Invalid, utf8_length(text_, b));
}

}  // namespace mitl::detail
