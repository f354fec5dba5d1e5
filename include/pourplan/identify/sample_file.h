#pragma once
/// \file
/// Sample files: the recorded pours of one identification run or one shard of it (JSON,
/// schema "pourplan.samples/1", docs/identify.md), so that `pourplan identify merge` can fit
/// a model from shards made on separate machines.

#include <filesystem>
#include <string>
#include <utility>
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
  int draw = kPourDrawVersion;    ///< which draw the pours come from (identify::RandomPour)
  std::vector<PourResult> pours;  ///< the training pours, in index order; each with its samples
  /// The standing stop test's pours (identify::StopTestPour), in index order; never fitted.
  std::vector<PourResult> stop_test;
  double wall_seconds = 0.0;  ///< of making this set
  std::string command;        ///< the command that made it

  std::vector<model::PourSample> AllSamples() const;  ///< of the training pours
};

/// The most pours one identification run may make.
inline constexpr int kMaxRuns = 100000;

/// Parses a shard "i/n" (1 <= i <= n <= kMaxRuns); throws InputError "WHAT: expected ...".
std::pair<int, int> ParseShard(const std::string& text, const std::string& what);

/// Writes `set` atomically.
void SaveSampleSet(const SampleSet& set, const std::filesystem::path& path);
/// Reads a sample file; throws InputError "FILE: KEY: expected ..., found ..." when malformed,
/// when a value is outside what identify itself accepts (the liquid, dx, seed, runs, shard,
/// each pour's index, tilt, durations, fill, knots and counts), or when the container
/// geometry does not match its recorded hash.
SampleSet LoadSampleSet(const std::filesystem::path& path);
/// Joins shards of one run: same container, liquid, dx, seed and run size, no pour twice.
/// Throws InputError naming the shard that disagrees.
SampleSet MergeSampleSets(const std::vector<SampleSet>& shards, const std::vector<std::string>& names);

}  // namespace pourplan::identify
