#include "mitl/model/grid.hpp"

#include <string>

namespace mitl {

std::string to_string(const Cell& c) { return "(" + std::to_string(c.row) + "," + std::to_string(c.col) + ")"; }

Grid::Grid(int rows, int cols, std::vector<bool> blocked) : rows_(rows), cols_(cols), blocked_(std::move(blocked)) {
  if (rows <= 0 || cols <= 0) throw InvalidArgument("Grid: rows and cols must be positive");
  if (static_cast<long long>(rows) * cols != static_cast<long long>(blocked_.size()))
    throw InvalidArgument("Grid: blocked mask size does not match rows * cols");
}

Result<Grid> Grid::from_ascii(std::string_view text) {
  std::vector<std::string> lines;
  std::string cur;
  for (char ch : text) {
    if (ch == '\n') {
      lines.push_back(cur);
      cur.clear();
    } else if (ch != '\r') {
      cur.push_back(ch);
    }
  }
  if (!cur.empty()) lines.push_back(cur);
  auto fail = [](int line, int col, std::string msg, std::string src) {
    Diagnostic d;
    d.line = line;
    d.column = col;
    d.message = std::move(msg);
    d.source_line = std::move(src);
    d.caret_begin = col > 0 ? col - 1 : 0;
    d.caret_length = col > 0 ? 1 : 0;
    return Result<Grid>::failure(std::move(d));
  };
  if (lines.empty()) return fail(1, 0, "map is empty", "");
  constexpr std::size_t kMaxSide = 4096;
  if (lines.size() > kMaxSide) return fail(static_cast<int>(kMaxSide) + 1, 0, "map has more than 4096 rows", "");
  const std::size_t cols = lines[0].size();
  if (cols == 0) return fail(1, 0, "map row 0 is empty", "");
  if (cols > kMaxSide) return fail(1, 0, "map has more than 4096 columns", "");
  std::vector<bool> blocked;
  blocked.reserve(lines.size() * cols);
  for (std::size_t r = 0; r < lines.size(); ++r) {
    const std::string& l = lines[r];
    if (l.size() != cols)
      return fail(static_cast<int>(r) + 1, static_cast<int>(std::min(l.size(), cols)) + 1,
                  "map row " + std::to_string(r) + " has " + std::to_string(l.size()) + " columns, row 0 has " +
                      std::to_string(cols) + " (ragged map)",
                  l);
    for (std::size_t c = 0; c < cols; ++c) {
      if (l[c] == '#') {
        blocked.push_back(true);
      } else if (l[c] == '.') {
        blocked.push_back(false);
      } else {
        return fail(static_cast<int>(r) + 1, static_cast<int>(c) + 1,
                    "map character at row " + std::to_string(r) + ", col " + std::to_string(c) +
                        " must be '#' or '.'",
                    l);
      }
    }
  }
  return Grid(static_cast<int>(lines.size()), static_cast<int>(cols), std::move(blocked));
}

std::vector<Cell> Grid::free_neighbors(Cell c) const {
  std::vector<Cell> out;
  const Cell cand[4] = {{c.row - 1, c.col}, {c.row + 1, c.col}, {c.row, c.col - 1}, {c.row, c.col + 1}};
  for (const Cell& n : cand)
    if (is_free(n)) out.push_back(n);
  return out;
}

std::vector<std::string> Grid::to_ascii() const {
  std::vector<std::string> out(static_cast<std::size_t>(rows_), std::string(static_cast<std::size_t>(cols_), '.'));
  for (int r = 0; r < rows_; ++r)
    for (int c = 0; c < cols_; ++c)
      if (blocked_[index({r, c})]) out[static_cast<std::size_t>(r)][static_cast<std::size_t>(c)] = '#';
  return out;
}

}  // namespace mitl
