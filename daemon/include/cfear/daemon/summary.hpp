#pragma once
// The daemon's counters as one JSON object, for batch jobs and the soak test: what cfeard's
// "cfeard stopped: …" log line says, machine-readable (cfeard --summary-json FILE).
#include <string>

#include "cfear/daemon/counters.hpp"

namespace cfear::daemon {

// {"version": …, "revision": …, "scans": …, "processed": …, "dropped": {…}, …}; every counter of
// Counters by its member name. A relaxed snapshot: exact once the threads are joined.
std::string summary_json(const Counters& counters);

// Writes summary_json to path (via a temporary file and rename, so a reader never sees half a
// file). Returns an empty string, or the error.
std::string write_summary_json(const Counters& counters, const std::string& path);

}  // namespace cfear::daemon
