#pragma once
// The list of problems check_trace() returns, shared by its parts (trace_check.cpp,
// replan_checker.cpp): at most 1000 lines, then one that says the rest are not listed.
#include <string>
#include <utility>
#include <vector>

#include "mitl/model/cell.hpp"

namespace mitl::trace_detail {

class Problems {
 public:
  /// A damaged trace could otherwise produce one problem per tick per robot.
  static constexpr std::size_t kMax = 1000;

  explicit Problems(std::vector<std::string>& out) : out_(out) {}
  void add(std::string line) {
    if (out_.size() < kMax) {
      out_.push_back(std::move(line));
    } else if (out_.size() == kMax) {
      out_.push_back("too many problems; the rest are not listed");
    }
  }
  /// "tick T: robot R: what".
  void at(Tick t, const std::string& robot, const std::string& what) {
    add("tick " + std::to_string(t) + ": robot " + robot + ": " + what);
  }

 private:
  std::vector<std::string>& out_;
};

}  // namespace mitl::trace_detail
