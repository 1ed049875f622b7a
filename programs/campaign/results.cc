// results.cc — Result lines: made from a run's output, read, appended, merged.
#include "programs/campaign/results.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

namespace uavm::programs::campaign {

namespace {

namespace fs = std::filesystem;

std::string LastLine(const std::string& text) {
  std::size_t end = text.find_last_not_of("\r\n");
  if (end == std::string::npos) return "";
  const std::size_t start = text.rfind('\n', end);
  return text.substr(start == std::string::npos ? 0 : start + 1, end - (start == std::string::npos ? 0 : start + 1) + 1);
}

Json RunFields(const Run& run) {
  Json j = Json::object();
  j["key"] = run.key;
  j["id"] = run.id;
  j["mission"] = run.mission;
  j["world"] = run.world;
  j["world_class"] = run.world_class;
  j["world_seed"] = run.world_seed ? Json(*run.world_seed) : Json(nullptr);
  j["seed"] = run.seed;
  j["mode"] = run.mode;
  Json params = Json::object();
  for (const auto& [k, v] : run.params.values) params[k] = v;
  j["params"] = params;
  j["params_label"] = run.params.Label();
  return j;
}

}  // namespace

Json MakeResult(const Run& run, int exit_code, const std::string& stdout_text, const std::string& stderr_text) {
  Json j = RunFields(run);
  j["exit_code"] = exit_code;
  Json summary;
  try {
    summary = Json::parse(LastLine(stdout_text));
  } catch (const std::exception&) {
    summary = nullptr;
  }
  const bool flown = summary.is_object() && summary.contains("success");
  j["flown"] = flown;
  const auto get = [&](const char* k) { return flown && summary.contains(k) ? summary[k] : Json(nullptr); };
  j["success"] = flown && summary["success"].is_boolean() ? summary["success"].get<bool>() : false;
  for (const char* k : {"collisions", "min_clearance_m", "sim_time_s", "windows_entered", "false_safe_estimates",
                        "finished", "mission_errors", "commands_refused", "trajectories_cut", "message"})
    j[k] = get(k);
  // Why it did not fly: uavm's one-line message (the loader's, the mission's), else a crash.
  std::string error;
  if (!flown) {
    error = LastLine(stderr_text);
    if (error.empty()) error = "no summary (exit code " + std::to_string(exit_code) + ")";
  }
  j["error"] = flown ? Json(nullptr) : Json(error);
  const Json passages = get("passages");
  j["passages"] = passages.is_array() ? Json(passages.size()) : Json(nullptr);
  const Json safe = get("safe_estimates");
  j["safe_estimates"] = safe.is_array() ? Json(safe.size()) : Json(nullptr);
  j["window_errors"] = get("window_errors");
  // The rooms entered (summary "explored"): the mean explored fraction of their reachable
  // area, how many, and each one's fraction (null when the summary has none).
  const Json explored = get("explored");
  const bool has_rooms = explored.is_object() && explored.contains("rooms") && explored["rooms"].is_array();
  Json fractions = Json::array();
  if (has_rooms)
    for (const Json& r : explored["rooms"])
      if (r.contains("fraction") && r["fraction"].is_number()) fractions.push_back(r["fraction"]);
  j["explored_fraction"] = has_rooms && explored.contains("mean_fraction") ? explored["mean_fraction"] : Json(nullptr);
  j["explored_rooms"] = has_rooms ? Json(fractions.size()) : Json(nullptr);
  j["explored_fractions"] = has_rooms ? fractions : Json(nullptr);
  j["report"] = nullptr;
  j["timing"] = {{"wall_time_s", get("wall_time_s")}, {"real_time_factor", get("real_time_factor")}};
  return j;
}

std::vector<Json> ReadResults(const std::string& path) {
  std::vector<Json> out;
  std::ifstream f(path);
  std::string line;
  while (std::getline(f, line)) {
    if (line.empty()) continue;
    try {
      Json j = Json::parse(line);
      if (j.is_object() && j.contains("key") && j["key"].is_string()) out.push_back(std::move(j));
    } catch (const std::exception&) {
      // A torn last line of a campaign that was killed: its run is flown again.
    }
  }
  return out;
}

bool AppendResult(const std::string& path, const Json& result, std::string* error) {
  const std::string line = result.dump(-1, ' ', false, Json::error_handler_t::replace) + "\n";
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd < 0) {
    *error = path + ": cannot open for appending";
    return false;
  }
  const ssize_t n = ::write(fd, line.data(), line.size());
  ::close(fd);
  if (n != static_cast<ssize_t>(line.size())) {
    *error = path + ": write failed";
    return false;
  }
  return true;
}

bool WriteResults(const std::string& path, const std::vector<Json>& results, std::string* error) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp, std::ios::trunc);
    for (const Json& r : results) f << r.dump(-1, ' ', false, Json::error_handler_t::replace) << "\n";
    if (!f) {
      *error = tmp + ": cannot write";
      return false;
    }
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) {
    *error = path + ": " + ec.message();
    return false;
  }
  return true;
}

std::vector<Json> Deduplicate(const std::vector<Json>& results) {
  std::vector<Json> out;
  std::set<std::string> seen;
  for (const Json& r : results)
    if (seen.insert(r["key"].get<std::string>()).second) out.push_back(r);
  std::stable_sort(out.begin(), out.end(),
                   [](const Json& a, const Json& b) { return a["key"].get<std::string>() < b["key"].get<std::string>(); });
  return out;
}

std::string CanonicalLine(const Json& result) {
  Json j = result;
  j.erase("timing");
  j.erase("report");
  return j.dump();
}

std::vector<Json> GatherResults(const std::string& dir, int* files_read) {
  std::vector<Json> all;
  *files_read = 0;
  const auto take = [&](const fs::path& file, const std::string& prefix) {
    std::error_code ec;
    if (!fs::is_regular_file(file, ec)) return;
    ++*files_read;
    for (Json r : ReadResults(file.string())) {
      if (r.contains("report") && r["report"].is_string()) r["report"] = prefix + r["report"].get<std::string>();
      all.push_back(std::move(r));
    }
  };
  take(fs::path(dir) / "results.jsonl", "");
  std::vector<fs::path> subdirs;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (e.is_directory()) subdirs.push_back(e.path());
  std::sort(subdirs.begin(), subdirs.end());  // the same merge whatever the directory order
  for (const fs::path& d : subdirs) take(d / "results.jsonl", d.filename().string() + "/");
  return Deduplicate(all);
}

}  // namespace uavm::programs::campaign
