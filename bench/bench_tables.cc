// Table building per built-in container at the default resolution, and lookups with their
// derivatives. Targets (issue: Foundation): build <= 1 s, a lookup <= 100 ns.
// Run: make bench  (writes bench/results/tables.json)

#include <benchmark/benchmark.h>

#include <random>

#include "pourplan/common/math.h"
#include "pourplan/geometry/container_tables.h"
#include "pourplan/scene/container_file.h"

namespace {
using pourplan::geometry::Container;
using pourplan::geometry::ContainerTables;

Container Load(const char* name) {
  return pourplan::scene::LoadContainerArgument(name);
}

void BM_BuildTables(benchmark::State& state, const char* name) {
  const Container c = Load(name);
  for (auto _ : state) {
    auto t = ContainerTables::Build(c);
    benchmark::DoNotOptimize(t);
  }
  state.counters["theta_samples"] = 181;
  state.counters["volume_samples"] = 201;
}
BENCHMARK_CAPTURE(BM_BuildTables, cylinder, "cylinder")->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_BuildTables, oval, "oval")->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_BuildTables, bottle, "bottle")->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_BuildTables, bowl, "bowl")->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_LookupWithDerivatives(benchmark::State& state) {
  const ContainerTables t = ContainerTables::Build(Load("oval"));
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<std::pair<double, double>> queries(4096);
  for (auto& q : queries) q = {u(rng) * pourplan::kPi, u(rng) * t.bounding_volume()};
  std::size_t k = 0;
  for (auto _ : state) {
    const auto& q = queries[k++ & 4095];
    auto s = t.Lookup(q.first, q.second);
    benchmark::DoNotOptimize(s);
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()));
}
BENCHMARK(BM_LookupWithDerivatives);

}  // namespace

BENCHMARK_MAIN();
