#pragma once
// The check that a DDS run's trace equals the single-process (`mitl sim`) trace apart from "run"
// (pids, transport, round times), shared by the tests that run the real processes
// (tests/integration/launch_test.cpp, tests/netns).
#include <gtest/gtest.h>

#include <algorithm>
#include <nlohmann/json.hpp>
#include <string>

namespace mitl::testing {

/// Adds one GoogleTest failure per top-level key whose value differs between `sim` and `dds`
/// once "run" is removed from both (for "events": the index and both values of the first
/// differing event, not two whole traces; for "robots": the first robot and key that differ,
/// and for a path its first differing change), and one when the key counts differ. Paths are
/// written as their changes (docs/trace.md), and that form is canonical, so equal paths are
/// equal JSON values.
inline void expect_trace_equal_apart_from_run(nlohmann::json sim, nlohmann::json dds) {
  sim.erase("run");
  dds.erase("run");
  const auto first_difference = [](const nlohmann::json& a, const nlohmann::json& b) -> std::string {
    for (std::size_t i = 0; i < std::max(a.size(), b.size()); ++i)
      if (i >= a.size() || i >= b.size() || a[i] != b[i])
        return "[" + std::to_string(i) + "]: sim " + (i < a.size() ? a[i].dump() : "none") + " vs dds " +
               (i < b.size() ? b[i].dump() : "none");
    return "";
  };
  for (const auto& [key, value] : sim.items()) {
    if (value == dds[key]) continue;
    std::string where = key;
    if (key == "events") where += first_difference(value, dds[key]);
    if (key == "robots" && value.is_object() && dds[key].is_object())
      for (const auto& [name, robot] : value.items()) {
        const nlohmann::json other = dds[key].value(name, nlohmann::json());
        if (robot == other) continue;
        where += "." + name;
        if (robot.is_object() && other.is_object())
          for (const auto& [field, v] : robot.items()) {
            const nlohmann::json w = other.value(field, nlohmann::json());
            if (v == w) continue;
            where += "." + field;
            if (field == "path" && v.is_object() && w.is_object())
              where += v.value("ticks", -1) != w.value("ticks", -1)
                           ? ": sim " + std::to_string(v.value("ticks", -1)) + " ticks vs dds " +
                                 std::to_string(w.value("ticks", -1))
                           : ".changes" + first_difference(v.value("changes", nlohmann::json::array()),
                                                           w.value("changes", nlohmann::json::array()));
            else
              where += ": sim " + v.dump() + " vs dds " + w.dump();
            break;
          }
        break;
      }
    ADD_FAILURE() << "the multi-process trace differs from mitl sim's at " << where;
  }
  EXPECT_EQ(sim.size(), dds.size());
}

}  // namespace mitl::testing
