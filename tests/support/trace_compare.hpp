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
/// differing event, not two whole traces), and one when the key counts differ.
inline void expect_trace_equal_apart_from_run(nlohmann::json sim, nlohmann::json dds) {
  sim.erase("run");
  dds.erase("run");
  for (const auto& [key, value] : sim.items()) {
    if (value == dds[key]) continue;
    std::string where = key;
    if (key == "events")
      for (std::size_t i = 0; i < std::max(value.size(), dds[key].size()); ++i)
        if (i >= value.size() || i >= dds[key].size() || value[i] != dds[key][i]) {
          where += "[" + std::to_string(i) + "]: sim " + (i < value.size() ? value[i].dump() : "none") + " vs dds " +
                   (i < dds[key].size() ? dds[key][i].dump() : "none");
          break;
        }
    ADD_FAILURE() << "the multi-process trace differs from mitl sim's at " << where;
  }
  EXPECT_EQ(sim.size(), dds.size());
}

}  // namespace mitl::testing
