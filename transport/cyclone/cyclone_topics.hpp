#pragma once
/// \file cyclone_topics.hpp
/// Topic names of the run (docs/design.md §3a), spelled as transport/fastdds/dds_util.hpp spells
/// them for Fast DDS: the vendors meet on the wire only if the names are equal byte for byte.
/// They are repeated here because that header includes Fast DDS.
#include <string>

namespace mitl::transport::cyclone {

/// World -> robot: its observations.
inline std::string obs_topic(const std::string& robot) { return "mitl/obs/" + robot; }
/// Robot -> world: its decisions.
inline std::string dec_topic(const std::string& robot) { return "mitl/dec/" + robot; }
/// Robot -> world: its life-cycle status (latched).
inline std::string status_topic(const std::string& robot) { return "mitl/status/" + robot; }
/// World -> everyone: start and end of the run.
inline const char* const kControlTopic = "mitl/control";
/// Operators -> world, and back: live tasks (protocol/task_desk.hpp).
inline const char* const kTaskTopic = "mitl/task";
inline const char* const kTaskReplyTopic = "mitl/task_reply";

}  // namespace mitl::transport::cyclone
