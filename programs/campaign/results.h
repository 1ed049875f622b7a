// results.h — A campaign's results: one JSON object a line (results.jsonl), one a run.
//
// A line holds the run (key, mission, world, class, seeds, mode, parameters), how it
// ended (exit code, success, collisions, false_safe_estimates, clearance, times, message,
// window errors, the explored fraction of the rooms entered: explored_fraction,
// explored_rooms, explored_fractions) and, for a failure, where its report is (relative to the results file).
// What depends on the machine — wall time and real-time factor — sits under "timing", so
// two campaigns of the same manifest compare equal on everything else
// (CanonicalLine) wherever and however they ran.
//
// Lines are appended whole with one write() on a file opened O_APPEND, so a campaign
// killed mid-way leaves at most a torn last line; ReadResults skips it (and any line that
// is not a result), the runner rewrites the file without it before appending, and the run
// is flown again on resume.
#pragma once

#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "programs/campaign/manifest.h"

namespace uavm::programs::campaign {

using Json = nlohmann::ordered_json;

// The result of a run from the exit code and stdout of its `uavm sim ... --quiet` (its
// last line the summary) and the last line of its stderr (the reason when it could not fly).
Json MakeResult(const Run& run, int exit_code, const std::string& stdout_text, const std::string& stderr_text);

// The lines of a results file that are results (with a "key"), in file order. A missing
// file is no results.
std::vector<Json> ReadResults(const std::string& path);
// Appends one line (and fsyncs nothing: a lost line is a run flown again).
bool AppendResult(const std::string& path, const Json& result, std::string* error);
// Writes them all, one a line, replacing the file (through a temporary and a rename).
bool WriteResults(const std::string& path, const std::vector<Json>& results, std::string* error);

// Keeps the first result of each key, sorted by key.
std::vector<Json> Deduplicate(const std::vector<Json>& results);

// The result without "timing" and "report", dumped: equal for equal flights.
std::string CanonicalLine(const Json& result);

// The merged results of DIR/results.jsonl and DIR/*/results.jsonl (the shards): report
// paths made relative to DIR, one a key, sorted by key.
std::vector<Json> GatherResults(const std::string& dir, int* files_read);

}  // namespace uavm::programs::campaign
