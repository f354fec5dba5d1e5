#include "pourplan/identify/sample_file.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "pourplan/common/error.h"
#include "pourplan/common/file_io.h"

namespace pourplan::identify {
namespace {
namespace fs = std::filesystem;

SampleSet Example(int first, int count) {
  SampleSet s;
  s.container = geometry::ContainerSpec{"cup", {{0.04, 0.0}, {0.04, 0.12}}, 0.004, 0.005};
  s.container_hash = geometry::Container(s.container).content_hash();
  s.dx = 0.006;
  s.seed = 3;
  s.runs = 10;
  s.shard = "1/2";
  s.command = "pourplan identify cup";
  for (int i = first; i < first + count; ++i) {
    PourResult p;
    p.spec = RandomPour(3, i);
    p.seeded_volume = 1e-4;
    for (int k = 0; k < 3; ++k) {
      model::PourSample m;
      m.pour = i;
      m.time = 0.01 * (k + 1);
      m.dt = 0.01;
      m.v_out = k == 1 ? std::nan("") : 0.5;
      m.dh_dynamic = k == 2 ? std::nan("") : 0.002;
      m.left = k;
      p.samples.push_back(m);
    }
    s.pours.push_back(p);
  }
  return s;
}

fs::path Temp(const std::string& name) {
  return fs::temp_directory_path() / ("pourplan_sample_file_test_" + name);
}

TEST(SampleFileTest, RoundTripKeepsEverySampleAndNaN) {
  const SampleSet s = Example(0, 2);
  SaveSampleSet(s, Temp("a.json"));
  const SampleSet r = LoadSampleSet(Temp("a.json"));
  EXPECT_EQ(r.container_hash, s.container_hash);
  EXPECT_EQ(r.container.profile.size(), 2u);
  EXPECT_EQ(r.dx, s.dx);
  ASSERT_EQ(r.pours.size(), 2u);
  EXPECT_EQ(r.pours[1].spec.knot_times, s.pours[1].spec.knot_times);
  ASSERT_EQ(r.AllSamples().size(), 6u);
  EXPECT_TRUE(std::isnan(r.pours[0].samples[1].v_out));
  EXPECT_TRUE(std::isnan(r.pours[0].samples[2].dh_dynamic));
  EXPECT_EQ(r.pours[0].samples[2].left, 2);
  // Each sample knows the point its pour turned about (for the centrifugal head).
  for (const auto& p : r.pours) {
    const Eigen::Vector2d expected =
        p.spec.pivot == fluid::TiltPivot::kLip ? Eigen::Vector2d(0.04, 0.12) : Eigen::Vector2d(0.0, 0.06);
    for (const auto& m : p.samples) EXPECT_EQ(m.pivot, expected);
  }
}

TEST(SampleFileTest, MergeJoinsShardsAndRefusesMismatches) {
  const SampleSet merged = MergeSampleSets({Example(5, 5), Example(0, 5)}, {"b.json", "a.json"});
  ASSERT_EQ(merged.pours.size(), 10u);
  EXPECT_EQ(merged.pours.front().spec.index, 0);
  EXPECT_EQ(merged.shard, "");
  EXPECT_THROW(MergeSampleSets({Example(0, 5), Example(4, 2)}, {"a", "b"}), InputError);
  SampleSet other = Example(5, 5);
  other.dx = 0.005;
  try {
    MergeSampleSets({Example(0, 5), other}, {"a.json", "b.json"});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("b.json: dx_m"), std::string::npos) << e.what();
  }
}

TEST(SampleFileTest, MalformedFilesAreRefusedWithTheKey) {
  WriteFileAtomically(Temp("bad.json"), "{\"schema\": \"pourplan.samples/1\", \"container\": {\"name\": 3}}");
  try {
    LoadSampleSet(Temp("bad.json"));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("container.name: expected a string"), std::string::npos) << e.what();
  }
  // A pivot other than lip or center is refused, not read as one of them.
  SaveSampleSet(Example(0, 1), Temp("pivot.json"));
  std::string text = ReadFile(Temp("pivot.json"));
  for (const char* p : {"\"pivot\":\"lip\"", "\"pivot\":\"center\""}) {
    const auto at = text.find(p);
    if (at != std::string::npos) text.replace(at, std::string(p).size(), "\"pivot\":\"wrist\"");
  }
  WriteFileAtomically(Temp("pivot.json"), text);
  try {
    LoadSampleSet(Temp("pivot.json"));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("pours[0].pivot: expected lip or center, found 'wrist'"),
              std::string::npos)
        << e.what();
  }
  WriteFileAtomically(Temp("bad2.json"), "not json");
  EXPECT_THROW(LoadSampleSet(Temp("bad2.json")), InputError);
}

}  // namespace
}  // namespace pourplan::identify
