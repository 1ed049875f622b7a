// campaign_command.cc — `uavm campaign`: many missions over many worlds (programs/campaign/).
//
//   uavm campaign MANIFEST [-j N] [--out DIR] [--shard i/N]     fly it here (resumable)
//   uavm campaign MANIFEST --emit parallel|slurm --shards N --out DIR   for a batch engine
//   uavm campaign --gather DIR [MANIFEST]                       merge the shards of DIR
//   uavm campaign --compare A B [--out DIR]                     two campaigns side by side
#include <unistd.h>

#include <climits>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "programs/campaign/batch_scripts.h"
#include "programs/campaign/campaign_report.h"
#include "programs/campaign/manifest.h"
#include "programs/campaign/results.h"
#include "programs/campaign/runner.h"
#include "programs/commands/common.h"

namespace uavm::programs::cli {

namespace {

namespace fs = std::filesystem;
using namespace uavm::programs::campaign;

struct CampaignOptions {
  std::string manifest, out, shard, emit, gather;
  std::vector<std::string> compare, sbatch_options;
  int jobs = 1, shards = 0;
  double run_timeout = 0.0;
  bool quiet = false, list = false;
};

std::string SelfPath() {
  char b[PATH_MAX];
  const ssize_t n = readlink("/proc/self/exe", b, sizeof b - 1);
  if (n <= 0) return "uavm";
  b[n] = 0;
  return b;
}

std::string Absolute(const std::string& p) {
  std::error_code ec;
  return fs::absolute(p, ec).lexically_normal().string();
}

// A campaign's results: DIR/results.jsonl, or the file itself.
std::vector<Json> ResultsOf(const std::string& where, std::string* error) {
  std::error_code ec;
  const std::string file = fs::is_directory(where, ec) ? where + "/results.jsonl" : where;
  if (!fs::is_regular_file(file, ec)) {
    *error = where + ": no results.jsonl";
    return {};
  }
  return Deduplicate(ReadResults(file));
}

int Compare(const CampaignOptions& o) {
  std::string error;
  const std::vector<Json> a = ResultsOf(o.compare[0], &error);
  if (!error.empty()) return BadInput("campaign", "--compare: " + error);
  const std::vector<Json> b = ResultsOf(o.compare[1], &error);
  if (!error.empty()) return BadInput("campaign", "--compare: " + error);
  const std::string out = o.out.empty() ? "campaign-compare" : o.out;
  if (!WriteComparison(a, o.compare[0], b, o.compare[1], out, &error)) return BadInput("campaign", error);
  std::printf("uavm campaign: %s/compare.html (%zu runs beside %zu)\n", out.c_str(), a.size(), b.size());
  return kSucceeded;
}

int Gather(const CampaignOptions& o) {
  int files = 0;
  std::error_code ec;
  if (!fs::is_directory(o.gather, ec)) return BadInput("campaign", "--gather " + o.gather + ": not a directory");
  const std::vector<Json> results = GatherResults(o.gather, &files);
  if (files == 0) return BadInput("campaign", "--gather " + o.gather + ": no results.jsonl in it or its subdirectories");
  std::string error;
  if (!WriteResults(o.gather + "/results.jsonl", results, &error)) return BadInput("campaign", error);
  std::string title = fs::path(Absolute(o.gather)).filename().string();
  int missing = 0;
  if (!o.manifest.empty()) {
    try {
      const Manifest m = LoadManifest(o.manifest);
      title = m.name;
      std::set<std::string> have;
      for (const Json& r : results) have.insert(r["key"].get<std::string>());
      for (const Run& run : ExpandRuns(m)) missing += !have.count(run.key);
    } catch (const ManifestError& e) {
      return BadInput("campaign", e.what());
    }
  }
  if (!WriteCampaignReport(results, title, o.gather, &error)) return BadInput("campaign", error);
  std::printf("uavm campaign: gathered %zu runs from %d results files into %s/results.jsonl; report %s/campaign.html%s\n",
              results.size(), files, o.gather.c_str(), o.gather.c_str(),
              missing ? (" (" + std::to_string(missing) + " runs of the manifest missing)").c_str() : "");
  return missing ? kFailed : kSucceeded;
}

int Emit(const CampaignOptions& o, const Manifest& m, std::size_t runs) {
  BatchOptions b;
  b.uavm = SelfPath();
  b.manifest = Absolute(o.manifest);
  b.out_dir = Absolute(o.out.empty() ? "campaign-" + m.name : o.out);
  // By default shards of ~10 runs: short enough to balance, long enough to pay the start.
  b.shards = o.shards > 0 ? o.shards : static_cast<int>(std::max<std::size_t>(1, (runs + 9) / 10));
  b.sbatch_options = o.sbatch_options;
  // Slurm writes its task logs there and does not make directories.
  std::error_code ec;
  fs::create_directories(b.out_dir, ec);
  if (ec) return BadInput("campaign", b.out_dir + ": cannot make it: " + ec.message());
  std::fputs(o.emit == "slurm" ? SlurmScript(b).c_str() : ParallelTasks(b).c_str(), stdout);
  return kSucceeded;
}

int RunCampaignCommand(const CampaignOptions& o) {
  if (!o.compare.empty()) return Compare(o);
  if (!o.gather.empty()) return Gather(o);
  if (o.manifest.empty()) return BadInput("campaign", "MANIFEST: missing (or --gather DIR, --compare A B)");
  Manifest m;
  try {
    m = LoadManifest(o.manifest);
  } catch (const ManifestError& e) {
    return BadInput("campaign", e.what());
  }
  std::vector<Run> runs = ExpandRuns(m);
  const std::size_t all = runs.size();
  std::string title = m.name;
  if (!o.shard.empty()) {
    int index = 0, count = 1;
    std::string error;
    if (!ParseShard(o.shard, &index, &count, &error)) return BadInput("campaign", error);
    runs = SelectShard(runs, index, count);
    title += " shard " + o.shard;
  }
  if (o.list) {
    for (const Run& r : runs) std::printf("%s\n", r.key.c_str());
    return kSucceeded;
  }
  if (!o.emit.empty()) return Emit(o, m, all);
  RunnerOptions ro;
  ro.uavm = SelfPath();
  ro.out_dir = o.out.empty() ? "campaign-" + m.name : o.out;
  ro.jobs = o.jobs;
  ro.run_timeout_s = o.run_timeout;
  ro.quiet = o.quiet;
  ro.interrupted = &g_interrupted;
  const RunnerOutcome r = RunCampaign(m, runs, ro);
  if (!r.error.empty()) std::fprintf(stderr, "uavm campaign: %s\n", r.error.c_str());
  std::string error;
  // The report is of this manifest (this shard): results of runs it no longer lists stay
  // in the file but not in the figures.
  std::set<std::string> selected;
  for (const Run& run : runs) selected.insert(run.key);
  std::vector<Json> results;
  for (const Json& j : Deduplicate(ReadResults(ro.out_dir + "/results.jsonl")))
    if (selected.count(j["key"].get<std::string>())) results.push_back(j);
  if (!WriteCampaignReport(results, title, ro.out_dir, &error)) std::fprintf(stderr, "uavm campaign: %s\n", error.c_str());
  int successes = 0;
  for (const Json& j : results) successes += j["success"].get<bool>();
  if (!o.quiet)
    std::printf("uavm campaign: %s: %d runs, %d already done, %d flown now (%d failed, %d could not fly)%s; "
                "%d of %zu results successful; report %s/campaign.html\n",
                m.name.c_str(), r.total, r.skipped, r.flown, r.failed, r.not_flown,
                r.interrupted ? ", interrupted (run it again to go on)" : "", successes, results.size(),
                ro.out_dir.c_str());
  return r.error.empty() && !r.interrupted && r.not_flown == 0 ? kSucceeded : kFailed;
}

}  // namespace

Command AddCampaignCommand(CLI::App& uavm) {
  auto o = std::make_shared<CampaignOptions>();
  CLI::App* app = uavm.add_subcommand("campaign", "many missions over many worlds, here or on a batch engine");
  LongDescription(app,
      "Flies every run of MANIFEST (missions x worlds x seeds x modes x parameter sets; docs/campaigns.md)\n"
      "as `uavm sim` processes, -j at a time, into DIR/results.jsonl (one JSON line a run, keyed: run\n"
      "the same command again and it goes on where it stopped), keeping the reports of the failures in\n"
      "DIR/reports and writing DIR/campaign.html and campaign.json (success rates with 95 % Wilson\n"
      "intervals per world class and mode, collisions, false SAFE estimates, failures). --emit writes a\n"
      "GNU parallel task list or a Slurm job array of shards; --gather merges their results; --compare\n"
      "puts two campaigns side by side. Exit 0: every run was flown (whatever its outcome); 1: a run\n"
      "could not fly, or the campaign was interrupted; 2: bad input.");
  auto* manifest = app->add_option("MANIFEST", o->manifest, "the campaign's manifest (a Lua file)")->type_name("FILE");
  auto* jobs = app->add_option("-j,--jobs", o->jobs, "runs at a time (default 1)")->type_name("N")->check(CLI::Range(1, 256));
  app->add_option("--out", o->out, "the campaign's directory (default campaign-NAME)")->type_name("DIR");
  auto* run_timeout = app->add_option("--run-timeout", o->run_timeout,
                                      "kill a run after S s of wall time: not flown, tried again on resume (default: never)")
                          ->type_name("S")
                          ->check(PositiveUpTo(86400, "seconds"));
  auto* shard = app->add_option("--shard", o->shard, "fly only the runs with index % N == i")->type_name("i/N");
  auto* emit = app->add_option("--emit", o->emit, "write a task list (parallel) or an sbatch script (slurm) to stdout")
                   ->type_name("parallel|slurm")
                   ->check(CLI::IsMember({"parallel", "slurm"}));
  app->add_option("--shards", o->shards, "with --emit: how many shards (default: one per 10 runs)")
      ->type_name("N")
      ->check(CLI::Range(1, 100000))
      ->needs(emit);
  app->add_option("--sbatch-option", o->sbatch_options, "with --emit slurm: an extra #SBATCH line (repeat)")
      ->type_name("OPT")
      ->needs(emit);
  auto* gather = app->add_option("--gather", o->gather, "merge DIR/*/results.jsonl into DIR/results.jsonl and its report")
                     ->type_name("DIR");
  auto* compare =
      app->add_option("--compare", o->compare, "write DIR/compare.html: campaign A beside B (directories or results files)")
          ->type_name("A B")
          ->expected(2);
  auto* list = app->add_flag("--list", o->list, "print the keys of the runs (of the shard) and exit");
  // Options that do nothing in a mode are refused, not ignored.
  for (CLI::Option* other : {jobs, shard, emit, list, run_timeout}) {
    gather->excludes(other);
    compare->excludes(other);
  }
  compare->excludes(gather)->excludes(manifest);
  emit->excludes(jobs)->excludes(shard)->excludes(list)->excludes(run_timeout);
  app->add_flag("--quiet", o->quiet, "no progress line and no closing line");
  app->footer(
      "\nExamples:\n"
      "  uavm campaign tests/campaign/small.lua -j 2 --out build/small\n"
      "  uavm campaign tests/campaign/small.lua --emit parallel --shards 4 --out /shared/c > tasks.txt\n"
      "  parallel --sshlogin 4/host1,4/host2 < tasks.txt && uavm campaign --gather /shared/c\n"
      "  uavm campaign tests/campaign/small.lua --emit slurm --shards 40 --out /shared/c > c.sbatch && sbatch c.sbatch\n"
      "  uavm campaign --compare before/ after/ --out cmp");
  return {app, [o] { return RunCampaignCommand(*o); }};
}

}  // namespace uavm::programs::cli
