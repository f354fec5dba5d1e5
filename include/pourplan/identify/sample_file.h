#pragma once
/// \file
/// Sample files: the recorded pours of one identification run or one shard of it (JSON,
/// schema "pourplan.samples/1", docs/identify.md), so that `pourplan identify merge` can fit
/// a model from shards made on separate machines.

#include <filesystem>
#include <string>
#include <vector>

#include "pourplan/identify/run_pour.h"

namespace pourplan::identify {

struct SampleSet {
  geometry::ContainerSpec container;  ///< the geometry, so that a merge can rebuild the tables
  std::string container_hash;         ///< geometry::Container::content_hash()
  Liquid liquid;
  double dx = 0.0;
  unsigned seed = 1;
  int runs = 0;                   ///< pours in the whole run (all shards)
  std::string shard;              ///< "i/n", or "" for a whole run
  std::vector<PourResult> pours;  ///< in index order; each with its samples
  double wall_seconds = 0.0;      ///< of making this set
  std::string command;            ///< the command that made it

  std::vector<model::PourSample> AllSamples() const;
};

/// Writes `set` atomically.
void SaveSampleSet(const SampleSet& set, const std::filesystem::path& path);
/// Reads a sample file; throws InputError "FILE: KEY: expected ..., found ..." when malformed
/// or when the container geometry does not match its recorded hash.
SampleSet LoadSampleSet(const std::filesystem::path& path);
/// Joins shards of one run: same container, liquid, dx, seed and run size, no pour twice.
/// Throws InputError naming the shard that disagrees.
SampleSet MergeSampleSets(const std::vector<SampleSet>& shards, const std::vector<std::string>& names);

}  // namespace pourplan::identify
