// What `heli log-info` reports of a PX4 ULog log (identification/logs/ulog_file.h), as JSON:
// the file's header and flags, info and multi-info messages, parameters and their changes,
// the topics with instance, samples, rate and fields, the logged messages, dropouts and the
// reader's warnings and notes.  Shared by the command line (--json) and the Python module.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>

#include "identification/logs/ulog_file.h"

namespace heli {
namespace ident {

// A ULog time stamp [us] in seconds.
inline double UlogSeconds(std::uint64_t us) { return 1e-6 * static_cast<double>(us); }

// Samples per second over the topic's time stamps; 0 when they do not span any time (PX4
// logs some topics with a constant time stamp).
double UlogTopicRateHz(const UlogTopic& topic);

// Keys (docs/identification.md, "PX4 ULog logs"): file, file_size_bytes, version,
// start_time_s, last_time_s, compat_flags, incompat_flags, appended_offsets, info,
// multi_info, parameters {count, changes, defaults, values}, topics [{name, multi_id,
// samples, rate_hz, first_time_s, last_time_s, fields}], messages, dropouts {count,
// total_ms, list}, sync_messages, warnings, notes.
nlohmann::ordered_json UlogSummaryJson(const UlogFile& file);

}  // namespace ident
}  // namespace heli
