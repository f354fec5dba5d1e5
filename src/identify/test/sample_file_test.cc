#include "pourplan/identify/sample_file.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>

#include "pourplan/common/error.h"
#include "pourplan/common/file_io.h"
#include "pourplan/geometry/container_tables.h"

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
    p.spec = RandomTiltPour(3, i);
    p.seeded_volume = 1e-4;
    for (int k = 0; k < 3; ++k) {
      model::PourSample m;
      m.pour = i;
      m.time = 0.01 * (k + 1);
      m.dt = 0.01;
      m.v_out = k == 1 ? 0.0 : 0.5;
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
  EXPECT_EQ(r.pours[0].samples[1].v_out, 0.0);
  EXPECT_TRUE(std::isnan(r.pours[0].samples[2].dh_dynamic));
  EXPECT_EQ(r.pours[0].samples[2].left, 2);
  // Each sample knows the point its pour turned about (for the centrifugal head).
  for (const auto& p : r.pours) {
    const Eigen::Vector2d expected =
        p.spec.pivot == fluid::TiltPivot::kLip ? Eigen::Vector2d(0.04, 0.12) : Eigen::Vector2d(0.0, 0.06);
    for (const auto& m : p.samples) EXPECT_EQ(m.pivot, expected);
  }
}

TEST(SampleFileTest, StopTestPoursAndStopPoursRoundTripAndMerge) {
  SampleSet a = Example(0, 2), b = Example(2, 2);
  const auto tables = geometry::ContainerTables::Build(geometry::Container(a.container));
  for (int i = 0; i < 2; ++i) {
    PourResult p = a.pours[static_cast<std::size_t>(i)];
    p.spec = StopTestPour(i, &tables);
    (i == 0 ? a : b).stop_test.push_back(p);
  }
  b.pours[0].spec = RandomStopPour(3, 2, &tables);
  SaveSampleSet(a, Temp("st_a.json"));
  SaveSampleSet(b, Temp("st_b.json"));
  const SampleSet ra = LoadSampleSet(Temp("st_a.json")), rb = LoadSampleSet(Temp("st_b.json"));
  EXPECT_EQ(ra.draw, kPourDrawVersion);
  ASSERT_EQ(ra.stop_test.size(), 1u);
  EXPECT_EQ(ra.stop_test[0].spec.kind, PourKind::kStop);
  EXPECT_EQ(ra.stop_test[0].spec.knot_thetas, a.stop_test[0].spec.knot_thetas);
  EXPECT_EQ(rb.pours[0].spec.kind, PourKind::kStop);
  EXPECT_EQ(rb.pours[0].spec.peak_theta, b.pours[0].spec.peak_theta);
  EXPECT_EQ(rb.pours[1].spec.kind, PourKind::kTilt);
  const SampleSet merged = MergeSampleSets({rb, ra}, {"b.json", "a.json"});
  ASSERT_EQ(merged.pours.size(), 4u);
  ASSERT_EQ(merged.stop_test.size(), 2u);
  EXPECT_EQ(merged.stop_test[1].spec.index, 1);
  EXPECT_EQ(merged.AllSamples().size(), 12u);  // the training pours' only
  EXPECT_THROW(MergeSampleSets({ra, ra}, {"a", "a2"}), InputError);
  // Shards of different draws are not one run.
  SampleSet old = b;
  old.draw = 1;
  try {
    MergeSampleSets({a, old}, {"a.json", "old.json"});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("old.json: draw: expected 2"), std::string::npos) << e.what();
  }
  // A file from before stop pours: no draw (1), no kinds (tilt), the largest tilt as final_theta.
  nlohmann::json j = nlohmann::json::parse(ReadFile(Temp("st_a.json")));
  j.erase("draw");
  j.erase("stop_test_pours");
  for (auto& q : j["pours"]) {
    q["final_theta"] = q["peak_theta"];
    q.erase("peak_theta");
    q.erase("kind");
  }
  WriteFileAtomically(Temp("st_old.json"), j.dump());
  const SampleSet before = LoadSampleSet(Temp("st_old.json"));
  EXPECT_EQ(before.draw, 1);
  EXPECT_TRUE(before.stop_test.empty());
  EXPECT_EQ(before.pours[1].spec.peak_theta, a.pours[1].spec.peak_theta);
  EXPECT_EQ(before.pours[1].spec.kind, PourKind::kTilt);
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
  // A number beyond a double is the parser's out_of_range, not its parse_error: bad input too.
  WriteFileAtomically(Temp("bad3.json"), "{\"dx_m\": 1e400}");
  EXPECT_THROW(LoadSampleSet(Temp("bad3.json")), InputError);
}

TEST(SampleFileTest, ValuesIdentifyWouldRefuseAreRefusedWithTheKey) {
  // identify merge used to fit a model from any of these (and wrote density: -1000 into it).
  SaveSampleSet(Example(0, 2), Temp("good.json"));
  const nlohmann::json good = nlohmann::json::parse(ReadFile(Temp("good.json")));
  struct Case {
    std::function<void(nlohmann::json&)> edit;
    std::string message;
  };
  const std::vector<Case> cases = {
      {[](nlohmann::json& j) { j["liquid"]["density"] = -1000; },
       "liquid.density: expected a density in (0, 100000] kg/m^3, found -1000"},
      {[](nlohmann::json& j) { j["liquid"]["viscosity"] = 1e5; },
       "liquid.viscosity: expected a dynamic viscosity in [0, 10000] Pa s, found 100000"},
      // Only the dynamic head may be missing (null); any other cell names the pour, row and column.
      {[](nlohmann::json& j) { j["pours"][0]["samples"][1][6] = nullptr; },
       "pours[0].samples[1][6] (v_out): expected a finite number, found null"},
      {[](nlohmann::json& j) { j["pours"][0]["samples"][0][2] = 0.0; },
       "pours[0].samples[0][2] (dt): expected a time step > 0 s, found 0.0"},
      {[](nlohmann::json& j) { j["pours"][0]["samples"][0][7] = 1.5; },
       "pours[0].samples[0][7] (left): expected a whole number >= 0, found 1.5"},
      {[](nlohmann::json& j) { j["dx_m"] = 0; }, "dx_m: expected a cell size > 0 m, found 0"},
      {[](nlohmann::json& j) { j["runs"] = 0; },
       "runs: expected a whole number of pours in [1, 100000], found 0"},
      {[](nlohmann::json& j) { j["seed"] = -1; },
       "seed: expected a whole number in [0, 4294967295], found -1"},
      {[](nlohmann::json& j) { j["seed"] = 1e300; },
       "seed: expected a whole number in [0, 4294967295], found 1e+300"},
      {[](nlohmann::json& j) { j["shard"] = "9/2"; },
       "shard: expected i/n with 1 <= i <= n <= 100000 (e.g. 3/8), found '9/2'"},
      {[](nlohmann::json& j) { j["shard"] = "1/99999999999"; },
       "shard: expected i/n with 1 <= i <= n <= 100000 (e.g. 3/8), found '1/99999999999'"},
      {[](nlohmann::json& j) { j["pours"][1]["index"] = 10; },
       "pours[1].index: expected a pour of the run, 0 to 9"},
      {[](nlohmann::json& j) { j["pours"][0]["fill_fraction"] = 1.5; },
       "pours[0].fill_fraction: expected a share of the container in (0, 1], found 1.5"},
      {[](nlohmann::json& j) { j["pours"][0]["knot_times"] = "soon"; },
       "pours[0].knot_times: expected a list of at least 2 finite numbers, found \"soon\""},
      {[](nlohmann::json& j) { j["pours"][0]["knot_thetas"].push_back(1.0); },
       "pours[0].knot_thetas: expected"},
      {[](nlohmann::json& j) { j["pours"][0]["knot_thetas"][1] = 4.0; },
       "pours[0].knot_thetas[1]: expected a tilt in [0, pi] rad, found 4"},
      {[](nlohmann::json& j) { j["pours"][0]["kind"] = "spill"; },
       "pours[0].kind: expected tilt or stop, found 'spill'"},
      {[](nlohmann::json& j) { j["draw"] = 3; }, "draw: expected a pour draw 1 to 2, found 3"},
      {[](nlohmann::json& j) {
         j["stop_test_pours"] = {j["pours"][0]};
         j["stop_test_pours"][0]["index"] = 20;
       },
       "stop_test_pours[0].index: expected a pour of the stop test, 0 to 19, found 20"},
  };
  for (const Case& c : cases) {
    nlohmann::json j = good;
    c.edit(j);
    WriteFileAtomically(Temp("edited.json"), j.dump());
    try {
      LoadSampleSet(Temp("edited.json"));
      ADD_FAILURE() << "accepted: " << c.message;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(c.message), std::string::npos) << e.what();
    }
  }
  EXPECT_EQ(ParseShard("3/8", "--shard"), std::make_pair(3, 8));
}

}  // namespace
}  // namespace pourplan::identify
