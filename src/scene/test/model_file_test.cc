#include "pourplan/scene/model_file.h"

#include <filesystem>
#include <initializer_list>
#include <string>
#include <utility>

#include <gtest/gtest.h>

#include "pourplan/common/error.h"
#include "pourplan/common/file_io.h"
#include "pourplan/scene/container_file.h"
#include "temp_files.h"

namespace pourplan::scene {
namespace {

class ModelFileTest : public testing::TempDirTest {};

ModelFile Example() {
  ModelFile m;
  m.container_name = "cylinder";
  m.container_hash = "00aa11bb22cc33dd";
  m.liquid = {"water", 1000, 0.001};
  m.dx = 0.005;
  m.runs = 127;
  m.runs_requested = 127;
  m.held_out_runs = 25;
  m.seed = 4;
  m.samples = 20000;
  m.outflow_samples = 9000;
  m.use = model::ModelForm::kLagged;
  FittedForm& paper = m.Form(model::ModelForm::kPaper);
  paper.coefficients.g = {0.9, 0.1, -0.02, 0.3, 0.2, 0.1};
  paper.quality.training = {100, 0.8, 0.05, 0.1};
  paper.quality.held_out = model::FitQuality{20, 0.7, 0.06, 0.12};
  paper.quality.held_out_max_volume_error = 0.04;
  paper.quality.held_out_mean_volume_error = 0.02;
  for (model::ModelForm f : {model::ModelForm::kDischarge, model::ModelForm::kLagged}) {
    m.Form(f) = paper;
    m.Form(f).coefficients.form = f;
    m.Form(f).coefficients.discharge = 0.72;
  }
  m.Form(model::ModelForm::kLagged).coefficients.lag_seconds = 0.07;
  m.Form(model::ModelForm::kLagged).coefficients.g[6] = 0.25;  // cross terms, lagged form only
  m.Form(model::ModelForm::kLagged).coefficients.g[8] = -0.125;
  m.Form(model::ModelForm::kLagged).coefficients.discharge_lead = 0.3;
  m.Form(model::ModelForm::kLagged).coefficients.discharge_head = 0.5;
  m.Form(model::ModelForm::kLagged).coefficients.discharge_head_tilt = 2.25;
  m.Form(model::ModelForm::kLagged).coefficients.discharge_tilt2 = -1.5;
  m.Form(model::ModelForm::kLagged).coefficients.spin_head = 1.0;
  m.Form(model::ModelForm::kLagged).coefficients.slosh_frequency = 12.5;
  m.Form(model::ModelForm::kLagged).coefficients.slosh_damping = 0.5;
  ModelQuality& lagged = m.Form(model::ModelForm::kLagged).quality;
  lagged.cross_validation_folds = 4;
  lagged.cross_validation_max_volume_error = 0.071;
  lagged.cross_validation_mean_volume_error = 0.031;
  lagged.stop_test = ModelQuality::StopTest{20, 0.045, 0.018, 0.0075};
  m.command = "pourplan identify cylinder --liquid \"water\" -o m.yaml";
  m.wall_seconds = 1234.5;
  m.note = "made from 127 pours";
  return m;
}

TEST_F(ModelFileTest, RoundTrip) {
  const ModelFile m = Example();
  SaveModelFile(m, dir_ / "m.yaml");
  const ModelFile r = LoadModelFile(dir_ / "m.yaml");
  EXPECT_EQ(r.container_hash, m.container_hash);
  EXPECT_EQ(r.use, model::ModelForm::kLagged);
  EXPECT_EQ(r.Selected().form, model::ModelForm::kLagged);
  EXPECT_DOUBLE_EQ(r.Selected().discharge, 0.72);
  EXPECT_DOUBLE_EQ(r.Selected().lag_seconds, 0.07);
  const FittedForm& paper = r.Form(model::ModelForm::kPaper);
  EXPECT_DOUBLE_EQ(paper.coefficients.discharge, 1.0);
  EXPECT_DOUBLE_EQ(paper.coefficients.lag_seconds, 0.0);
  EXPECT_DOUBLE_EQ(paper.coefficients.g[2], -0.02);
  ASSERT_TRUE(paper.quality.held_out.has_value());
  EXPECT_DOUBLE_EQ(paper.quality.held_out->relative_rmse, 0.12);
  EXPECT_DOUBLE_EQ(*r.Form(model::ModelForm::kDischarge).quality.held_out_max_volume_error, 0.04);
  EXPECT_DOUBLE_EQ(r.Form(model::ModelForm::kDischarge).coefficients.lag_seconds, 0.0);
  EXPECT_EQ(r.command, m.command);
  EXPECT_EQ(r.runs, 127);
  EXPECT_DOUBLE_EQ(r.Selected().g[6], 0.25);
  EXPECT_DOUBLE_EQ(r.Selected().g[7], 0.0);
  EXPECT_DOUBLE_EQ(r.Selected().g[8], -0.125);
  EXPECT_DOUBLE_EQ(r.Selected().discharge_lead, 0.3);
  EXPECT_DOUBLE_EQ(r.Form(model::ModelForm::kDischarge).coefficients.discharge_lead, 0.0);
  EXPECT_DOUBLE_EQ(r.Selected().spin_head, 1.0);
  EXPECT_DOUBLE_EQ(r.Form(model::ModelForm::kDischarge).coefficients.spin_head, 0.0);
  EXPECT_DOUBLE_EQ(r.Selected().slosh_frequency, 12.5);
  EXPECT_DOUBLE_EQ(r.Selected().slosh_damping, 0.5);
  EXPECT_DOUBLE_EQ(r.Selected().discharge_head, 0.5);
  EXPECT_DOUBLE_EQ(r.Selected().discharge_head_tilt, 2.25);
  EXPECT_DOUBLE_EQ(r.Selected().discharge_tilt2, -1.5);
  EXPECT_DOUBLE_EQ(r.Form(model::ModelForm::kDischarge).coefficients.discharge_head, 0.0);
  // A version-4 file (no head terms in kappa) reads as the same model with them at 0; a
  // version-3 file (no centrifugal head either) with it at 0 too; a version-2 file (no cross
  // terms, no lead either) with those at 0 too.
  // `text` with each {piece, replacement} made (each piece must be there).
  using Edits = std::initializer_list<std::pair<std::string, std::string>>;
  auto edited = [](std::string text, Edits edits) {
    for (const auto& [piece, replacement] : edits) {
      const auto at = text.find(piece);
      EXPECT_NE(at, std::string::npos) << piece;
      if (at != std::string::npos) text.replace(at, piece.size(), replacement);
    }
    return text;
  };
  // A version-5 file (no stop test) reads the same.
  const std::string v5 = edited(ReadFile(dir_ / "m.yaml"), {{"version: 6", "version: 5"}});
  EXPECT_DOUBLE_EQ(LoadModelFile(Write("v5.yaml", v5)).Selected().discharge_head, 0.5);
  const std::string v4 = edited(v5, {{"version: 5", "version: 4"},
                                                            {"    discharge_head: 0.5\n", ""},
                                                            {"    discharge_head_tilt: 2.25\n", ""},
                                                            {"    discharge_tilt2: -1.5\n", ""}});
  const ModelFile four = LoadModelFile(Write("v4.yaml", v4));
  EXPECT_DOUBLE_EQ(four.Selected().discharge_head, 0.0);
  EXPECT_DOUBLE_EQ(four.Selected().discharge_head_tilt, 0.0);
  EXPECT_DOUBLE_EQ(four.Selected().discharge_tilt2, 0.0);
  EXPECT_DOUBLE_EQ(four.Selected().slosh_frequency, 12.5);
  const std::string v3 = edited(v4, {{"version: 4", "version: 3"},
                                     {"    spin_head: 1\n", ""},
                                     {"    slosh_frequency: 12.5\n", ""},
                                     {"    slosh_damping: 0.5\n", ""}});
  const ModelFile three = LoadModelFile(Write("v3.yaml", v3));
  EXPECT_DOUBLE_EQ(three.Selected().spin_head, 0.0);
  EXPECT_DOUBLE_EQ(three.Selected().slosh_frequency, 0.0);
  EXPECT_DOUBLE_EQ(three.Selected().discharge_lead, 0.3);
  const std::string v2 = edited(v3, {{"version: 3", "version: 2"},
                                     {", sw: 0.25, sw2: 0, s2w: -0.125", ""},
                                     {"    discharge_lead: 0.3\n", ""}});
  const ModelFile old = LoadModelFile(Write("v2.yaml", v2));
  EXPECT_DOUBLE_EQ(old.Selected().g[6], 0.0);
  EXPECT_DOUBLE_EQ(old.Selected().g[8], 0.0);
  EXPECT_DOUBLE_EQ(old.Selected().discharge_lead, 0.0);
  EXPECT_DOUBLE_EQ(old.Selected().spin_head, 0.0);
  EXPECT_DOUBLE_EQ(old.Selected().lag_seconds, 0.07);
  // Cross-validation reads back where it was run, and is absent where it was not.
  EXPECT_FALSE(paper.quality.cross_validation_max_volume_error.has_value());
  const ModelQuality& lagged = r.Form(model::ModelForm::kLagged).quality;
  ASSERT_TRUE(lagged.cross_validation_max_volume_error.has_value());
  EXPECT_EQ(lagged.cross_validation_folds, 4);
  EXPECT_DOUBLE_EQ(*lagged.cross_validation_max_volume_error, 0.071);
  EXPECT_DOUBLE_EQ(*lagged.cross_validation_mean_volume_error, 0.031);
  // So does the stop test.
  EXPECT_FALSE(paper.quality.stop_test.has_value());
  ASSERT_TRUE(lagged.stop_test.has_value());
  EXPECT_EQ(lagged.stop_test->pours, 20);
  EXPECT_DOUBLE_EQ(lagged.stop_test->max_volume_error, 0.045);
  EXPECT_DOUBLE_EQ(lagged.stop_test->max_final_volume_error, 0.018);
  EXPECT_DOUBLE_EQ(lagged.stop_test->mean_final_volume_error, 0.0075);
  const std::string no_pours =
      edited(ReadFile(dir_ / "m.yaml"), {{"stop_test: {pours: 20", "stop_test: {pours: 0"}});
  try {
    LoadModelFile(Write("st.yaml", no_pours));
    ADD_FAILURE() << "a stop test of no pours was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("forms.lagged.stop_test.pours: expected at least 1 pour"),
              std::string::npos)
        << e.what();
  }
  // A model from the full 127 pours has nothing to note: an empty note reads back empty.
  ModelFile plain = m;
  plain.note.clear();
  SaveModelFile(plain, dir_ / "plain.yaml");
  EXPECT_EQ(LoadModelFile(dir_ / "plain.yaml").note, "");
}

TEST_F(ModelFileTest, ErrorsNameTheLineAndKey) {
  SaveModelFile(Example(), dir_ / "m.yaml");
  // The one-line error LoadModelFile gives for `text` written to `name` ("" and a failure if none).
  auto error_of = [&](const std::string& name, const std::string& text) -> std::string {
    try {
      LoadModelFile(Write(name, text));
    } catch (const InputError& e) {
      return e.what();
    }
    ADD_FAILURE() << name << " loaded";
    return "";
  };
  const std::string good = ReadFile(dir_ / "m.yaml");
  std::string text = good;
  const auto at = text.find("use: lagged");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 11, "use: cubic ");
  const std::string bad = error_of("bad.yaml", text);
  EXPECT_NE(bad.find("bad.yaml:"), std::string::npos) << bad;
  EXPECT_NE(bad.find("use: expected paper, discharge or lagged"), std::string::npos) << bad;
  // A cross-validation of fewer than 2 folds is no cross-validation.
  std::string folds = good;
  folds.replace(folds.find("folds: 4"), 8, "folds: 1");
  const std::string few = error_of("folds.yaml", folds);
  EXPECT_NE(few.find("forms.lagged.cross_validation.folds: expected at least 2 folds"), std::string::npos)
      << few;
  // A version-1 file (two forms, no lag) is refused with the way out.
  std::string old = good;
  old.replace(old.find("version: 6"), 10, "version: 1");
  const std::string v1 = error_of("old.yaml", old);
  EXPECT_NE(v1.find("old.yaml:2: version: expected 2"), std::string::npos) << v1;
  EXPECT_NE(v1.find("identify merge"), std::string::npos) << v1;
  // A centrifugal-head gain out of [0, 2] is refused, naming it.
  std::string spin = good;
  spin.replace(spin.find("spin_head: 1"), 12, "spin_head: 3");
  const std::string gain = error_of("spin.yaml", spin);
  EXPECT_NE(gain.find("forms.lagged.spin_head: expected a gain in [0, 2]"), std::string::npos) << gain;
  // A second-order lag needs a positive damping ratio.
  std::string slosh = good;
  slosh.replace(slosh.find("slosh_damping: 0.5"), 18, "slosh_damping: 0  ");
  const std::string zeta = error_of("slosh.yaml", slosh);
  EXPECT_NE(zeta.find("forms.lagged.slosh_damping: expected a damping ratio > 0"), std::string::npos) << zeta;
}

TEST_F(ModelFileTest, LiquidFiles) {
  const model::Liquid water = LoadLiquidArgument("water");
  EXPECT_EQ(water.name, "water");
  EXPECT_DOUBLE_EQ(water.viscosity, 0.001);
  EXPECT_DOUBLE_EQ(LoadLiquidArgument("viscous").viscosity, 0.01);
  EXPECT_THROW(LoadLiquidArgument("honey_from_mars"), InputError);
  const auto bad = Write("bad.yaml", "name: x\ndensity: -3\nviscosity: 0.1\n");
  try {
    LoadLiquidFile(bad);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.yaml:2: density: expected a density > 0"), std::string::npos)
        << e.what();
  }
}

TEST(ShippedModelsTest, EachMatchesItsBuiltInContainerAndLiquid) {
  // data/models/CONTAINER_LIQUID.yaml: made from the built-in container it names (same
  // content hash) and the built-in liquid, and a model from fewer pours than asked-for 127
  // says so in its note.
  int models = 0;
  for (const auto& entry : std::filesystem::directory_iterator(DataDir() / "models")) {
    if (entry.path().extension() != ".yaml") continue;
    ++models;
    const ModelFile m = LoadModelFile(entry.path());
    const std::string stem = entry.path().stem().string();
    const std::string container = stem.substr(0, stem.find('_')), liquid = stem.substr(stem.find('_') + 1);
    EXPECT_EQ(m.container_name, container) << stem;
    EXPECT_EQ(m.container_hash, LoadContainerArgument(container).content_hash()) << stem;
    const model::Liquid l = LoadLiquidArgument(liquid);
    EXPECT_EQ(m.liquid.viscosity, l.viscosity) << stem;
    EXPECT_EQ(m.liquid.density, l.density) << stem;
    EXPECT_FALSE(m.command.empty()) << stem;
    EXPECT_GT(m.wall_seconds, 0.0) << stem;
    if (m.runs < 127) {
      EXPECT_NE(m.note.find("fewer"), std::string::npos) << stem;
    }
    // The form the planner uses carries its cross-validated volume error (made by the
    // command since cross-validation exists).
    const ModelQuality& q = m.Form(m.use).quality;
    ASSERT_TRUE(q.cross_validation_max_volume_error.has_value()) << stem;
    EXPECT_GE(q.cross_validation_folds, 2) << stem;
    EXPECT_GE(*q.cross_validation_max_volume_error, *q.cross_validation_mean_volume_error) << stem;
    // Its lagged form takes in the centrifugal head of the turn (made since it exists).
    EXPECT_EQ(m.Form(model::ModelForm::kLagged).coefficients.spin_head, 1.0) << stem;
  }
  EXPECT_GE(models, 2);
}

}  // namespace
}  // namespace pourplan::scene
