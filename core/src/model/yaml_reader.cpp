#include "yaml_reader.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <system_error>

namespace mitl::detail {
namespace {

// yaml-cpp marks quoted scalars with the non-specific tag "!" and plain ones with "?"; an
// explicit !!str also makes a string. Numbers must be plain so that "11" stays a string.
bool is_string_tagged(const YAML::Node& n) { return n.Tag() == "!" || n.Tag() == "tag:yaml.org,2002:str"; }

std::string kind_of(const YAML::Node& n) {
  if (!n || n.IsNull()) return "nothing";
  if (n.IsSequence()) return "a sequence";
  if (n.IsMap()) return "a mapping";
  if (is_string_tagged(n)) return "the string \"" + n.Scalar() + "\"";
  return "'" + n.Scalar() + "'";
}

std::string join(std::initializer_list<std::string_view> words) {
  std::string out;
  for (std::string_view w : words) {
    if (!out.empty()) out += ", ";
    out += w;
  }
  return out;
}

std::string format_number(double v) {
  std::string s = std::to_string(v);
  while (!s.empty() && s.back() == '0') s.pop_back();
  if (!s.empty() && s.back() == '.') s.pop_back();
  return s;
}

}  // namespace

YAML::Mark Field::mark() const {
  if (is_null()) return key_mark;
  const YAML::Mark m = node.Mark();
  return m.line < 0 ? key_mark : m;
}

YamlSource::YamlSource(std::string_view text, std::string file) : text_(text), file_(std::move(file)) {
  line_starts_.push_back(0);
  for (std::size_t i = 0; i < text_.size(); ++i)
    if (text_[i] == '\n') line_starts_.push_back(i + 1);
}

std::string_view YamlSource::line(int zero_based) const {
  if (zero_based < 0 || zero_based >= line_count()) return {};
  const std::size_t b = line_starts_[static_cast<std::size_t>(zero_based)];
  std::size_t e = text_.find('\n', b);
  if (e == std::string_view::npos) e = text_.size();
  if (e > b && text_[e - 1] == '\r') --e;
  return text_.substr(b, e - b);
}

Diagnostic YamlSource::diagnostic_at(int line_no, int column, std::string key, std::string message,
                                     int caret_length) const {
  Diagnostic d;
  d.file = file_;
  d.line = line_no > 0 ? line_no : 1;
  d.column = column > 0 ? column : 0;
  d.key = std::move(key);
  d.message = std::move(message);
  const std::string_view src = line(d.line - 1);
  // Very long lines (a fuzzer's, or a huge one-line map) would make the caret useless.
  if (!src.empty() && src.size() <= 400 && d.column > 0 && static_cast<std::size_t>(d.column) <= src.size() + 1) {
    d.source_line = std::string(src);
    d.caret_begin = d.column - 1;
    const int room = std::max(1, static_cast<int>(src.size()) - d.caret_begin);
    d.caret_length = std::clamp(caret_length, 1, room);
  }
  return d;
}

Diagnostic YamlSource::diagnostic(const YAML::Mark& m, std::string key, std::string message, int caret_length) const {
  if (m.line < 0) return diagnostic_at(1, 0, std::move(key), std::move(message), 0);
  return diagnostic_at(m.line + 1, m.column + 1, std::move(key), std::move(message), caret_length);
}

int YamlSource::token_length(const YAML::Mark& m) const {
  const std::string_view l = line(m.line);
  if (m.column < 0 || static_cast<std::size_t>(m.column) >= l.size()) return 1;
  const std::string_view rest = l.substr(static_cast<std::size_t>(m.column));
  const char open = rest.front();
  if (open == '"' || open == '\'') {
    for (std::size_t i = 1; i < rest.size(); ++i) {
      if (open == '"' && rest[i] == '\\') {
        ++i;
      } else if (rest[i] == open) {
        return static_cast<int>(i + 1);
      }
    }
    return static_cast<int>(rest.size());
  }
  if (open == '[' || open == '{' || open == '|' || open == '>') return 1;
  // A plain scalar ends at a flow indicator, at ": " or at " #".
  std::size_t i = 0;
  while (i < rest.size()) {
    const char c = rest[i];
    if (c == ',' || c == ']' || c == '}') break;
    if (c == ':' && (i + 1 == rest.size() || rest[i + 1] == ' ')) break;
    if (c == '#' && i > 0 && rest[i - 1] == ' ') break;
    ++i;
  }
  while (i > 1 && rest[i - 1] == ' ') --i;
  return std::max<int>(1, static_cast<int>(i));
}

std::pair<int, int> YamlSource::content_start(const YAML::Mark& m) const {
  if (m.line < 0) return {0, 0};
  const std::string_view l = line(m.line);
  const char c = (m.column >= 0 && static_cast<std::size_t>(m.column) < l.size()) ? l[static_cast<std::size_t>(m.column)] : ' ';
  if (c == '"' || c == '\'') return {m.line + 1, m.column + 2};
  if (c == '|' || c == '>') {
    for (int ln = m.line + 1; ln < line_count(); ++ln) {
      const std::string_view body = line(ln);
      const std::size_t first = body.find_first_not_of(' ');
      if (first != std::string_view::npos) return {ln + 1, static_cast<int>(first) + 1};
    }
  }
  return {m.line + 1, m.column + 1};
}

void YamlSource::fail(const Field& f, std::string message) const {
  const YAML::Mark m = f.mark();
  const int len = (!f.is_null() && f.node.IsScalar()) ? token_length(m) : 1;
  throw LoadFailure{diagnostic(m, f.path, std::move(message), len)};
}

void YamlSource::fail_key(const Field& f, std::string message) const {
  throw LoadFailure{diagnostic(f.key_mark, f.path, std::move(message), std::max<int>(1, static_cast<int>(f.name.size())))};
}

void YamlSource::fail_at(const YAML::Mark& m, std::string key, std::string message) const {
  throw LoadFailure{diagnostic(m, std::move(key), std::move(message))};
}

NestingScan scan_flow_nesting(std::string_view text, int limit) {
  NestingScan scan;
  int depth = 0;
  char quote = 0;
  bool comment = false;
  char prev = '\n';
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (comment) {
      if (c == '\n') comment = false;
    } else if (quote != 0) {
      if (quote == '"' && c == '\\') {
        ++i;  // skip the escaped character
      } else if (c == quote) {
        quote = 0;
      }
    } else if (c == '#' && (prev == ' ' || prev == '\t' || prev == '\n')) {
      comment = true;
    } else if ((c == '"' || c == '\'') &&
               (prev == ' ' || prev == '\t' || prev == '\n' || prev == '[' || prev == '{' || prev == ',' || prev == ':')) {
      quote = c;
    } else if (c == '[' || c == '{') {
      ++depth;
      scan.max_depth = std::max(scan.max_depth, depth);
      if (depth > limit && scan.exceeded_at == std::string_view::npos) scan.exceeded_at = i;
    } else if ((c == ']' || c == '}') && depth > 0) {
      --depth;
    }
    prev = c;
  }
  return scan;
}

namespace {

bool is_document_marker(std::string_view line) {
  if (line.size() < 3 || (line.substr(0, 3) != "---" && line.substr(0, 3) != "...")) return false;
  return line.size() == 3 || line[3] == ' ' || line[3] == '\t' || line[3] == '\r';
}

// True when `line` (a marker's tail or a whole line) carries more than blanks and a comment.
bool line_has_content(std::string_view line) {
  const std::size_t first = line.find_first_not_of(" \t\r");
  return first != std::string_view::npos && line[first] != '#';
}

template <class Visit>
void for_each_line(std::string_view text, Visit visit) {
  std::size_t begin = 0;
  while (begin <= text.size()) {
    std::size_t end = text.find('\n', begin);
    if (end == std::string_view::npos) end = text.size();
    if (!visit(text.substr(begin, end - begin), begin)) return;
    begin = end + 1;
  }
}

}  // namespace

std::size_t find_second_document(std::string_view text) {
  bool content = false;
  std::size_t found = std::string_view::npos;
  for_each_line(text, [&](std::string_view line, std::size_t offset) {
    if (is_document_marker(line)) {
      if (content) {
        found = offset;
        return false;
      }
      content = line_has_content(line.substr(3));
    } else if (!content && !line.empty() && line.front() == '%') {
      // a directive (%YAML, %TAG) belongs to the document that follows
    } else if (line_has_content(line)) {
      content = true;
    }
    return true;
  });
  return found;
}

bool has_content(std::string_view text) {
  bool content = false;
  for_each_line(text, [&](std::string_view line, std::size_t) {
    if (is_document_marker(line)) {
      content = line_has_content(line.substr(3));
    } else if (line.empty() || line.front() != '%') {
      content = line_has_content(line);
    }
    return !content;
  });
  return content;
}

std::vector<Field> read_map(const YamlSource& src, const Field& f, std::initializer_list<std::string_view> allowed) {
  if (f.is_null() || !f.node.IsMap())
    src.fail(f, "must be a mapping of keys to values, got " + kind_of(f.node));
  std::vector<Field> out;
  for (auto it = f.node.begin(); it != f.node.end(); ++it) {
    const YAML::Node key = it->first;
    const YAML::Mark key_mark = key.Mark().line >= 0 ? key.Mark() : f.mark();
    if (!key || !key.IsScalar() || key.Scalar().empty())
      src.fail_at(key_mark, f.path, "every key must be a non-empty name, got " + kind_of(key));
    const std::string name = key.Scalar();
    Field entry{it->second, f.path.empty() ? name : f.path + "." + name, name, key_mark};
    if (const Field* first = find_entry(out, name); first != nullptr)
      src.fail_key(entry, "duplicate key '" + name + "' (first given at line " + std::to_string(first->key_mark.line + 1) + ")");
    if (allowed.size() > 0 && std::find(allowed.begin(), allowed.end(), name) == allowed.end())
      src.fail_key(entry, "unknown key '" + name + "'" + (f.path.empty() ? "" : " in '" + f.path + "'") +
                              " (allowed: " + join(allowed) + ")");
    out.push_back(std::move(entry));
  }
  return out;
}

const Field* find_entry(const std::vector<Field>& entries, std::string_view key) {
  for (const Field& e : entries)
    if (e.name == key) return &e;
  return nullptr;
}

const Field& require_entry(const YamlSource& src, const std::vector<Field>& entries, std::string_view key,
                           const Field& parent) {
  if (const Field* e = find_entry(entries, key); e != nullptr) return *e;
  const std::string path = parent.path.empty() ? std::string(key) : parent.path + "." + std::string(key);
  const std::string where = parent.path.empty() ? "the scenario" : "'" + parent.path + "'";
  throw LoadFailure{src.diagnostic(parent.key_mark, path, "missing required key '" + std::string(key) + "' in " + where,
                                   std::max<int>(1, static_cast<int>(parent.name.size())))};
}

long long read_int(const YamlSource& src, const Field& f, long long lo, long long hi) {
  const std::string range = " between " + std::to_string(lo) + " and " + std::to_string(hi);
  if (f.is_null() || !f.node.IsScalar() || is_string_tagged(f.node))
    src.fail(f, "must be an integer" + range + ", got " + kind_of(f.node));
  const std::string& s = f.node.Scalar();
  // from_chars takes no leading '+'; YAML plain integers may have one (but not "+-1").
  const bool plus = !s.empty() && s.front() == '+';
  const std::string_view digits = std::string_view(s).substr(plus ? 1 : 0);
  long long v = 0;
  const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), v);
  const bool whole = !digits.empty() && end == digits.data() + digits.size() && !(plus && digits.front() == '-');
  if (ec == std::errc::result_out_of_range) src.fail(f, "integer '" + s + "' is far too large; must be" + range);
  if (ec != std::errc() || !whole) src.fail(f, "must be an integer" + range + ", got " + kind_of(f.node));
  if (v < lo || v > hi) src.fail(f, "must be" + range + ", got " + s);
  return v;
}

double read_number(const YamlSource& src, const Field& f, double lo, double hi) {
  const std::string range = " between " + format_number(lo) + " and " + format_number(hi);
  if (f.is_null() || !f.node.IsScalar() || is_string_tagged(f.node))
    src.fail(f, "must be a number" + range + ", got " + kind_of(f.node));
  const std::string& s = f.node.Scalar();
  const bool plus = !s.empty() && s.front() == '+';
  const std::string_view text = std::string_view(s).substr(plus ? 1 : 0);
  double v = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v, std::chars_format::general);
  const bool whole = !text.empty() && end == text.data() + text.size() && !(plus && text.front() == '-');
  if (ec == std::errc::result_out_of_range || (ec == std::errc() && whole && !std::isfinite(v)))
    src.fail(f, "number '" + s + "' is out of range; must be" + range);
  if (ec != std::errc() || !whole) src.fail(f, "must be a number" + range + ", got " + kind_of(f.node));
  if (!(v >= lo && v <= hi)) src.fail(f, "must be" + range + ", got " + s);
  return v;
}

std::string read_string(const YamlSource& src, const Field& f) {
  if (f.is_null() || !f.node.IsScalar()) src.fail(f, "must be a string, got " + kind_of(f.node));
  return f.node.Scalar();
}

bool read_bool(const YamlSource& src, const Field& f) {
  if (!f.is_null() && f.node.IsScalar() && !is_string_tagged(f.node)) {
    const std::string& s = f.node.Scalar();
    if (s == "true" || s == "True" || s == "TRUE") return true;
    if (s == "false" || s == "False" || s == "FALSE") return false;
  }
  src.fail(f, "must be true or false, got " + kind_of(f.node));
}

std::string read_choice(const YamlSource& src, const Field& f, std::initializer_list<std::string_view> choices) {
  if (!f.is_null() && f.node.IsScalar()) {
    const std::string& s = f.node.Scalar();
    if (std::find(choices.begin(), choices.end(), s) != choices.end()) return s;
  }
  src.fail(f, "must be one of " + join(choices) + ", got " + kind_of(f.node));
}

std::pair<int, int> read_int_pair(const YamlSource& src, const Field& f, std::string_view shape) {
  if (f.is_null() || !f.node.IsSequence() || f.node.size() != 2)
    src.fail(f, "must be a pair " + std::string(shape) + ", got " + kind_of(f.node) +
                    (!f.is_null() && f.node.IsSequence() ? " of " + std::to_string(f.node.size()) + " elements" : ""));
  constexpr long long kLimit = 1'000'000'000;
  int v[2] = {0, 0};
  const YAML::Node& seq = f.node;  // const: operator[] must not insert anything
  for (std::size_t i = 0; i < 2; ++i) {
    const YAML::Node item = seq[i];
    const YAML::Mark m = item.Mark().line >= 0 ? item.Mark() : f.mark();
    v[i] = static_cast<int>(read_int(src, Field{item, f.path, f.name, m}, -kLimit, kLimit));
  }
  return {v[0], v[1]};
}

YAML::Node load_single_document(const YamlSource& src, std::string_view what, int max_nesting) {
  const NestingScan scan = scan_flow_nesting(src.text(), max_nesting);
  if (scan.exceeded_at != std::string_view::npos) {
    const std::string_view before = src.text().substr(0, scan.exceeded_at);
    const int line = static_cast<int>(std::count(before.begin(), before.end(), '\n'));
    const std::size_t nl = before.rfind('\n');
    const int col = static_cast<int>(nl == std::string_view::npos ? scan.exceeded_at : scan.exceeded_at - nl - 1);
    throw LoadFailure{
        src.diagnostic_at(line + 1, col + 1, "", "YAML nesting deeper than " + std::to_string(max_nesting) + " levels")};
  }
  if (const std::size_t second = find_second_document(src.text()); second != std::string_view::npos) {
    const std::string_view before = src.text().substr(0, second);
    const int line = static_cast<int>(std::count(before.begin(), before.end(), '\n'));
    throw LoadFailure{
        src.diagnostic_at(line + 1, 1, "", "a " + std::string(what) + " file holds exactly one YAML document", 3)};
  }
  YAML::Node doc;
  try {
    doc = YAML::Load(std::string(src.text()));
  } catch (const YAML::Exception& e) {
    throw LoadFailure{src.diagnostic(e.mark, "", "YAML syntax error: " + e.msg)};
  } catch (const std::exception& e) {
    // yaml-cpp may also throw standard exceptions (bad_alloc, conversions) on hostile input.
    throw LoadFailure{src.diagnostic_at(1, 0, "", std::string("cannot read YAML: ") + e.what())};
  }
  if ((!doc || doc.IsNull()) && !has_content(src.text()))
    throw LoadFailure{src.diagnostic_at(1, 0, "", "the " + std::string(what) + " is empty")};
  return doc;
}

}  // namespace mitl::detail
