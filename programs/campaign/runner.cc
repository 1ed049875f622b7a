// runner.cc — The local campaign: fork/exec of uavm sim per run, results appended as they end.
#include "programs/campaign/runner.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "drivers/sim/world_generator.h"
#include "programs/campaign/results.h"

namespace uavm::programs::campaign {

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

std::string ReadAll(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

// The world file a run flies: the manifest's, or the generated one written into DIR/worlds.
std::string WorldFile(const Manifest& m, const Run& run, const std::string& out_dir, std::string* error) {
  if (!run.world_seed) return ResolvePath(m, run.world);
  const fs::path file = fs::path(out_dir) / "worlds" / (run.world_class + "-" + std::to_string(*run.world_seed) + ".lua");
  fs::path meta = file;
  meta.replace_extension(".json");
  std::error_code ec;
  if (fs::exists(file, ec) && fs::exists(meta, ec)) return fs::absolute(file, ec).string();
  // The world file and its metadata (GeneratedWorldJson: the features results carry).
  const auto write = [&](const fs::path& path, const std::string& text) {
    const std::string tmp = path.string() + ".tmp";
    {
      std::ofstream f(tmp);
      f << text;
      if (!f) {
        *error = tmp + ": cannot write";
        return false;
      }
    }
    fs::rename(tmp, path, ec);
    if (ec) *error = path.string() + ": " + ec.message();
    return !ec;
  };
  try {
    const sim::GeneratedWorld g = sim::GenerateWorld(*run.world_seed, run.world_class);
    fs::create_directories(file.parent_path(), ec);
    if (!write(meta, sim::GeneratedWorldJson(g) + "\n") || !write(file, g.lua)) return "";
  } catch (const std::exception& e) {
    *error = run.world + ": " + e.what();
    return "";
  }
  return fs::absolute(file, ec).string();
}

// The features of a generated world (its metadata beside it), else null.
Json WorldFeatures(const std::string& world_file, const Run& run) {
  if (!run.world_seed) return nullptr;
  fs::path meta(world_file);
  meta.replace_extension(".json");
  try {
    const Json j = Json::parse(ReadAll(meta.string()));
    return j.contains("features") ? j["features"] : Json(nullptr);
  } catch (const std::exception&) {
    return nullptr;
  }
}

struct Running {
  Run run;
  std::string world, out, err, report;
  Clock::time_point start;
  bool killed = false;  // by the run timeout
};

// stdout and stderr into files, then exec: the child touches nothing of the parent's.
pid_t Spawn(const std::vector<std::string>& argv, const std::string& out, const std::string& err) {
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const pid_t pid = fork();
  if (pid != 0) return pid;
  const int o = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  const int e = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  const int null = ::open("/dev/null", O_RDONLY);
  if (o < 0 || e < 0 || null < 0) _exit(127);
  dup2(null, 0);
  dup2(o, 1);
  dup2(e, 2);
  execv(args[0], args.data());
  std::fprintf(stderr, "uavm campaign: cannot run %s: %s\n", args[0], std::strerror(errno));
  _exit(127);
}

class Progress {
 public:
  Progress(bool enabled, int todo) : enabled_(enabled), tty_(isatty(2)), todo_(todo) {}
  void Update(int done, int failed, int running, bool final = false) {
    if (!enabled_ || todo_ == 0) return;
    const double elapsed = std::chrono::duration<double>(Clock::now() - start_).count();
    if (!final && !tty_ && elapsed - last_ < 10.0) return;  // a log gets a line every 10 s
    last_ = elapsed;
    std::string left = "?";
    if (done > 0) left = FormatDuration(elapsed / done * (todo_ - done));
    char line[256];
    std::snprintf(line, sizeof line, "campaign: %d/%d done, %d failed, %d running, %s elapsed, ~%s left", done, todo_,
                  failed, running, FormatDuration(elapsed).c_str(), done == todo_ ? "0 s" : left.c_str());
    if (tty_)
      std::fprintf(stderr, "\r%s\033[K%s", line, final ? "\n" : "");
    else
      std::fprintf(stderr, "%s\n", line);
    std::fflush(stderr);
  }

 private:
  bool enabled_, tty_;
  int todo_;
  double last_ = -1e9;
  Clock::time_point start_ = Clock::now();
};

}  // namespace

std::string FormatDuration(double s) {
  if (!(s >= 0)) s = 0;
  const long t = static_cast<long>(s + 0.5);
  char b[32];
  if (t < 60)
    std::snprintf(b, sizeof b, "%ld s", t);
  else if (t < 3600)
    std::snprintf(b, sizeof b, "%ld:%02ld", t / 60, t % 60);
  else
    std::snprintf(b, sizeof b, "%ld:%02ld:%02ld", t / 3600, t / 60 % 60, t % 60);
  return b;
}

std::vector<std::string> RunCommandLine(const Manifest& m, const Run& run, const std::string& world_file,
                                        const std::string& uavm, const std::string& report_dir) {
  std::vector<std::string> a = {uavm, "sim", ResolvePath(m, run.mission), "--world", world_file, "--seed",
                                std::to_string(run.seed), "--mode", run.mode, "--quiet"};
  for (const auto& [k, v] : run.params.values) a.insert(a.end(), {"--param", k + "=" + v});
  if (!m.config.empty()) a.insert(a.end(), {"--config", ResolvePath(m, m.config)});
  if (m.time_limit) {
    char b[32];
    std::snprintf(b, sizeof b, "%.17g", *m.time_limit);
    a.insert(a.end(), {"--time-limit", b});
  }
  if (!report_dir.empty()) a.insert(a.end(), {"--report", report_dir});
  return a;
}

RunnerOutcome RunCampaign(const Manifest& m, const std::vector<Run>& runs, const RunnerOptions& opts) {
  RunnerOutcome r;
  r.total = static_cast<int>(runs.size());
  std::error_code ec;
  const fs::path dir(opts.out_dir);
  fs::create_directories(dir / "tmp", ec);
  fs::create_directories(dir / "reports", ec);
  if (ec) {
    r.error = opts.out_dir + ": cannot make it: " + ec.message();
    return r;
  }
  const std::string results_file = (dir / "results.jsonl").string();
  std::set<std::string> done;
  // Runs that could not fly (a world or mission refused, a crash) are tried again: their
  // lines go, with a torn last line (a campaign killed while writing, which would swallow
  // the next result) — the file is rewritten with the flown results only.
  std::vector<Json> kept;
  for (const Json& j : ReadResults(results_file))
    if (j.value("flown", false)) kept.push_back(j);
  for (const Json& j : kept) done.insert(j["key"].get<std::string>());
  const std::string text = ReadAll(results_file);
  const auto lines = static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n'));
  if (!text.empty() && (text.back() != '\n' || lines != kept.size())) {
    std::string error;
    if (!WriteResults(results_file, kept, &error)) {
      r.error = error;
      return r;
    }
  }
  std::vector<const Run*> todo;
  for (const Run& run : runs) {
    if (done.count(run.key))
      ++r.skipped;
    else
      todo.push_back(&run);
  }
  Progress progress(!opts.quiet, static_cast<int>(todo.size()));
  std::map<pid_t, Running> running;
  std::size_t next = 0;
  const int jobs = opts.jobs < 1 ? 1 : opts.jobs;
  bool report_progress = false;
  const auto stop = [&] { return opts.interrupted && opts.interrupted->load(); };
  while ((next < todo.size() && !stop() && r.error.empty()) || !running.empty()) {
    while (running.size() < static_cast<std::size_t>(jobs) && next < todo.size() && !stop() && r.error.empty()) {
      const Run& run = *todo[next++];
      std::string error;
      const std::string world = WorldFile(m, run, opts.out_dir, &error);
      if (world.empty()) {
        r.error = error;
        break;
      }
      Running job;
      job.run = run;
      job.world = world;
      job.out = (dir / "tmp" / (run.id + ".out")).string();
      job.err = (dir / "tmp" / (run.id + ".err")).string();
      job.report = (dir / "reports" / run.id).string();
      job.start = Clock::now();
      fs::remove_all(job.report, ec);  // a report of an interrupted run is stale
      const pid_t pid = Spawn(RunCommandLine(m, run, world, opts.uavm, job.report), job.out, job.err);
      if (pid < 0) {
        r.error = std::string("fork: ") + std::strerror(errno);
        break;
      }
      running.emplace(pid, std::move(job));
    }
    if (running.empty()) break;
    if (report_progress) progress.Update(r.flown, r.failed, static_cast<int>(running.size()));
    report_progress = false;
    int status = 0;
    struct rusage usage {};
    // With a run timeout: poll (every 10 ms, ~1 % of the shortest runs) and kill the late.
    const pid_t pid = wait4(-1, &status, opts.run_timeout_s > 0 ? WNOHANG : 0, &usage);
    if (pid < 0) {
      if (errno == EINTR) continue;
      r.error = std::string("wait4: ") + std::strerror(errno);
      break;
    }
    if (pid == 0) {
      for (auto& [p, job] : running)
        if (!job.killed && std::chrono::duration<double>(Clock::now() - job.start).count() > opts.run_timeout_s) {
          kill(p, SIGKILL);
          job.killed = true;
        }
      usleep(10000);
      continue;
    }
    auto it = running.find(pid);
    if (it == running.end()) continue;
    Running job = std::move(it->second);
    running.erase(it);
    // A run that ended because of Ctrl-C did not end by itself: not a result.
    if (stop()) {
      r.interrupted = true;
      fs::remove(job.out, ec);
      fs::remove(job.err, ec);
      fs::remove_all(job.report, ec);
      continue;
    }
    const int code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    std::string err = ReadAll(job.err);
    if (job.killed) {
      char why[96];
      std::snprintf(why, sizeof why, "\nkilled after %g s of wall time (--run-timeout)\n", opts.run_timeout_s);
      err += why;
    }
    Json result = MakeResult(job.run, code, job.killed ? "" : ReadAll(job.out), err);
    result["world_features"] = WorldFeatures(job.world, job.run);
    // The run's own CPU time (its process, user + system): what a mission costs on a
    // machine whatever else runs on it, for missions per core-hour.
    const double cpu = static_cast<double>(usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) +
                       1e-6 * static_cast<double>(usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
    result["timing"]["cpu_s"] = std::round(cpu * 1e4) / 1e4;
    result["timing"]["wall_s"] =
        std::round(std::chrono::duration<double>(Clock::now() - job.start).count() * 1e4) / 1e4;
    const bool success = result["success"].get<bool>();
    if (success || !fs::exists(fs::path(job.report) / "report.html", ec))
      fs::remove_all(job.report, ec);
    else
      result["report"] = "reports/" + job.run.id + "/report.html";
    fs::remove(job.out, ec);
    fs::remove(job.err, ec);
    std::string error;
    if (!AppendResult(results_file, result, &error)) r.error = error;
    ++r.flown;
    if (!success) ++r.failed;
    if (!result["flown"].get<bool>()) ++r.not_flown;
    report_progress = true;  // once the free slots are filled again
  }
  if (stop()) r.interrupted = true;
  progress.Update(r.flown, r.failed, 0, true);
  fs::remove(dir / "tmp", ec);  // only when empty
  return r;
}

}  // namespace uavm::programs::campaign
