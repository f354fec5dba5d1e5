#include "pourplan/scene/particle_frames.h"

#include <gtest/gtest.h>

#include "pourplan/common/error.h"

namespace pourplan::scene {
namespace {

ParticleFrames TwoFrames() {
  ParticleFrames f;
  f.box = Eigen::AlignedBox3d(Eigen::Vector3d(-0.5, -0.2, 0.0), Eigen::Vector3d(0.5, 0.3, 0.7));
  f.particles_total = 9;
  f.stride = 3;
  f.particle_count = 3;
  f.dx_m = 0.005;
  f.AddFrame(0.0, {{-0.5, -0.2, 0.0}, {0.1, 0.05, 0.35}, {0.5, 0.3, 0.7}},
             {ParticleClass::kSource, ParticleClass::kAirborne, ParticleClass::kTarget});
  // Outside the box: clamped to it.
  f.AddFrame(0.1, {{-2.0, 0.0, 0.1}, {0.2, 0.1, 0.2}, {0.0, 9.0, 0.3}},
             {ParticleClass::kSpilled, ParticleClass::kTarget, ParticleClass::kTarget});
  return f;
}

TEST(ParticleFramesTest, RoundTripWithinOneQuantizationStep) {
  const ParticleFrames f = TwoFrames();
  const std::string bytes = EncodeParticleFrames(f);
  EXPECT_EQ(bytes.substr(0, 8), "PPFRAMES");
  // Each frame padded to 4 bytes: 3 particles x 7 bytes -> 24.
  const ParticleFrames g = DecodeParticleFrames(bytes, "test");
  ASSERT_EQ(g.frame_count(), 2);
  EXPECT_EQ(g.particle_count, 3);
  EXPECT_EQ(g.stride, 3);
  EXPECT_EQ(g.particles_total, 9);
  EXPECT_DOUBLE_EQ(g.times_s[1], 0.1);
  EXPECT_DOUBLE_EQ(g.dx_m, 0.005);
  const Eigen::Vector3d step = (f.box.max() - f.box.min()) / kQuantizationSteps;
  const Eigen::Vector3d p = g.Position(0, 1);
  for (int a = 0; a < 3; ++a)
    EXPECT_LE(std::abs(p[a] - Eigen::Vector3d(0.1, 0.05, 0.35)[a]), step[a] / 2 + 1e-12);
  EXPECT_TRUE(g.Position(0, 0).isApprox(f.box.min()));
  EXPECT_TRUE(g.Position(0, 2).isApprox(f.box.max()));
  EXPECT_NEAR(g.Position(1, 0).x(), -0.5, 1e-12);  // clamped
  EXPECT_NEAR(g.Position(1, 2).y(), 0.3, 1e-12);
  EXPECT_EQ(g.classes, f.classes);
  EXPECT_EQ(EncodeParticleFrames(g), bytes);
}

TEST(ParticleFramesTest, BrokenFilesAreRefusedWithWhatIsWrong) {
  const std::string bytes = EncodeParticleFrames(TwoFrames());
  auto refused = [](const std::string& b, const std::string& message) {
    try {
      DecodeParticleFrames(b, "f.frames");
      ADD_FAILURE() << "accepted: " << message;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << e.what();
      EXPECT_EQ(std::string(e.what()).rfind("f.frames: ", 0), 0u) << e.what();
    }
  };
  refused("VTK\n", "expected a particle frames file");
  refused(bytes.substr(0, 20), "the file is cut short");
  refused(bytes.substr(0, bytes.size() - 4), "expected 2 frames of 24 bytes, found 44");
  std::string bad_class = bytes;
  bad_class[bytes.size() - 24 + 18 + 1] = 7;  // second frame, second particle's class
  refused(bad_class, "frame 1: particle 1: expected a class below 4, found 7");
  std::string other = bytes;
  other.replace(other.find("pourplan.frames/1"), 17, "pourplan.frames/9");
  refused(other, "header: expected \"format\": \"pourplan.frames/1\"");
  std::string times = bytes;
  times.replace(times.find("[0.0,0.1]"), 9, "[0.1,0.0]");
  refused(times, "times_s: expected finite, increasing times");
}

}  // namespace
}  // namespace pourplan::scene
