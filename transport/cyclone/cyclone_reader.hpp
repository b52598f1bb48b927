#pragma once
/// \file cyclone_reader.hpp
/// Taking samples from a Cyclone reader, one at a time, as serialized data first: the bytes are
/// checked (cyclone_string_scan.hpp) for strings with a NUL inside, which a C sample can no
/// longer show, and for payloads Cyclone's own check lets through cut short, and only then
/// deserialized into the generated C type.
#include <dds/dds.h>

#include <functional>

#include "cyclone_wire.hpp"

namespace mitl::transport::cyclone {

/// What take_next() did.
enum class Take {
  Sample,    ///< a sample with data is in `sample`, its writer in `writer`
  Rejected,  ///< a sample whose serialized form has a string with a NUL inside, is cut short,
             ///< or does not deserialize; `writer` says whose
  Unheard,   ///< a sample whose writer the caller's `admit` refused (not the pinned peer):
             ///< dropped from its sample info, neither scanned nor decoded; `writer` says whose
  NoData,    ///< a sample without data (a writer went away, the instance was disposed)
  Empty,     ///< nothing left to take, or the reader is gone
};

/// Whether the samples of a writer (by its instance handle) are worth decoding.
using Admit = std::function<bool(dds_instance_handle_t)>;

/// Takes the next sample of `reader`, whose type is `type` (an idlc descriptor), into the
/// zeroed C sample `sample` of that type. A sample with data is first offered to `admit` (when
/// set) with its writer, from the sample info: Cyclone's serialized take is the cheapest point
/// to drop a writer that is not the pinned peer, before any byte of it is looked at.
[[nodiscard]] Take take_next(dds_entity_t reader, const dds_topic_descriptor_t& type, void* sample,
                             dds_instance_handle_t& writer, const Admit& admit = {});

/// take_next() for generated type T; clears `sample` first.
template <class T>
[[nodiscard]] Take take_next(dds_entity_t reader, CSample<T>& sample, dds_instance_handle_t& writer,
                             const Admit& admit = {}) {
  sample.clear();
  return take_next(reader, descriptor<T>(), &sample.get(), writer, admit);
}

}  // namespace mitl::transport::cyclone
