// summary_json.cc — The summary's schema and its one-line form (see summary_json.h).
#include "programs/summary_json.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace uavm::programs {

Json SummarySkeleton() {
  Json j = Json::object();
  // The contract (DESIGN.md: `uavm sim`), in its order.
  for (const char* k : {"success", "collisions", "min_clearance_m", "sim_time_s", "wall_time_s", "real_time_factor",
                        "windows_entered", "mode", "seed", "window_errors", "false_safe_estimates", "message"})
    j[k] = nullptr;
  // Every mode: what was flown, how it ended, what the engine did.
  for (const char* k : {"finished", "world", "mission", "mission_errors", "commands_refused", "trajectories_cut"})
    j[k] = nullptr;
  // From the simulator's truth: passages (which window, which way), every estimate that
  // was ever SAFE, what the UAV did after the mission's first error.
  for (const char* k : {"passages", "safe_estimates", "after_first_error"}) j[k] = nullptr;
  // From the simulator's truth: how much of each room entered the LiDAR saw (explored_area.h).
  j["explored"] = nullptr;
  return j;
}

namespace {
void Write(const Json& j, std::string* out) {
  if (j.is_object()) {
    *out += '{';
    bool first = true;
    for (const auto& [key, value] : j.items()) {
      if (!first) *out += ", ";
      first = false;
      *out += Json(key).dump(-1, ' ', false, Json::error_handler_t::replace);
      *out += ": ";
      Write(value, out);
    }
    *out += '}';
  } else if (j.is_array()) {
    *out += '[';
    for (std::size_t i = 0; i < j.size(); ++i) {
      if (i) *out += ", ";
      Write(j[i], out);
    }
    *out += ']';
  } else {
    // Strings escaped (quotes, control characters, invalid UTF-8 replaced), numbers in
    // their shortest round-trip form.
    *out += j.dump(-1, ' ', false, Json::error_handler_t::replace);
  }
}
}  // namespace

std::string SummaryLine(const Json& json) {
  std::string out;
  Write(json, &out);
  return out;
}

Json Rounded(double v) {
  if (!std::isfinite(v)) return nullptr;
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return std::strtod(buf, nullptr);
}

}  // namespace uavm::programs
