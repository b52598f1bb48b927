#pragma once
// The JSON Schemas the journal's channels name (journal_writer.hpp). The foxglove.* ones
// describe the subset of Foxglove's message schemas the journal writes (every required
// field); Foxglove recognises them by name. The mitl.* ones are this project's (docs/trace.md).
#include <string_view>

namespace mitl::journal_detail {

extern const std::string_view kRunSchema;        // mitl.JournalRun  (/mitl/run)
extern const std::string_view kTicksSchema;      // mitl.TickBatch   (/mitl/ticks)
extern const std::string_view kRoundSchema;      // mitl.Round       (/mitl/round)
extern const std::string_view kEndSchema;        // mitl.RunEnd      (/mitl/end)
extern const std::string_view kSceneSchema;      // foxglove.SceneUpdate (/scene)
extern const std::string_view kLogSchema;        // foxglove.Log     (/log)

}  // namespace mitl::journal_detail
