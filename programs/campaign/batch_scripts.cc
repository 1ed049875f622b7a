// batch_scripts.cc — GNU parallel task lists and Slurm job-array scripts for a campaign.
#include "programs/campaign/batch_scripts.h"

#include <sstream>

namespace uavm::programs::campaign {

std::string ShellQuote(const std::string& s) {
  std::string o = "'";
  for (char c : s) o += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return o + "'";
}

std::string ParallelTasks(const BatchOptions& o) {
  std::ostringstream s;
  for (int i = 0; i < o.shards; ++i)
    s << ShellQuote(o.uavm) << " campaign " << ShellQuote(o.manifest) << " --shard " << i << "/" << o.shards
      << " --out " << ShellQuote(o.out_dir + "/shard-" + std::to_string(i)) << " -j 1 --quiet\n";
  return s.str();
}

std::string SlurmScript(const BatchOptions& o) {
  std::ostringstream s;
  s << "#!/bin/sh\n"
    << "# A uavm campaign as a Slurm job array: one task a shard (written by uavm campaign --emit slurm).\n"
    << "# Submit: sbatch THIS_FILE; afterwards: uavm campaign --gather " << ShellQuote(o.out_dir) << "\n"
    << "#SBATCH --job-name=uavm-campaign\n"
    << "#SBATCH --array=0-" << o.shards - 1 << "\n"
    << "#SBATCH --ntasks=1\n"
    << "#SBATCH --cpus-per-task=1\n"
    << "#SBATCH --output=" << o.out_dir << "/slurm-%A_%a.out\n";
  for (const std::string& opt : o.sbatch_options) s << "#SBATCH " << opt << "\n";
  s << "set -eu\n"
    << "exec " << ShellQuote(o.uavm) << " campaign " << ShellQuote(o.manifest) << " --shard \"$SLURM_ARRAY_TASK_ID/"
    << o.shards << "\" --out " << ShellQuote(o.out_dir) << "/shard-\"$SLURM_ARRAY_TASK_ID\" -j 1 --quiet\n";
  return s.str();
}

}  // namespace uavm::programs::campaign
