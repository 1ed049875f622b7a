// batch_scripts.h — A campaign handed to a batch engine: GNU parallel's task list, a Slurm job array.
//
// When one machine is not enough the campaign is cut into N shards (`--shard i/N`: every
// N-th run) and each shard is a `uavm campaign MANIFEST --shard i/N --out DIR/shard-i`
// of its own. Paths are made absolute so the tasks run from any directory on any host
// that sees the same files (a shared directory for DIR). `uavm campaign --gather DIR`
// merges the shards' results.jsonl afterwards (one result a key, so a shard run twice
// or a task retried does no harm).
#pragma once

#include <string>
#include <vector>

namespace uavm::programs::campaign {

struct BatchOptions {
  std::string uavm;      // absolute path of the uavm program
  std::string manifest;  // absolute path of the manifest
  std::string out_dir;   // absolute DIR (shared)
  int shards = 1;
  std::vector<std::string> sbatch_options;  // extra "#SBATCH ..." lines (e.g. --partition=x)
};

// Single-quoted for sh (a ' inside becomes '\'').
std::string ShellQuote(const std::string& s);

// One line per shard: `uavm campaign MANIFEST --shard i/N --out DIR/shard-i -j 1 --quiet`.
std::string ParallelTasks(const BatchOptions& o);

// An sbatch script: `#SBATCH --array=0-(N-1)`, each task its shard into DIR/shard-$ID.
std::string SlurmScript(const BatchOptions& o);

}  // namespace uavm::programs::campaign
