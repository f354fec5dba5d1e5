// The pourplan CLI as a user runs it: exit codes, one-line errors, outputs and no partial files.

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>

namespace {
namespace fs = std::filesystem;

struct CliRun {
  int code = -1;
  std::string out;
  std::string err;
};

class CliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() / (std::string("pourplan_cli_") + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  CliRun Pourplan(const std::string& args) const {
    const fs::path out = dir_ / "stdout.txt", err = dir_ / "stderr.txt";
    const std::string cmd = "cd '" + dir_.string() + "' && '" POURPLAN_BINARY "' " + args + " > '" +
                            out.string() + "' 2> '" + err.string() + "'";
    const int status = std::system(cmd.c_str());
    CliRun r;
    r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.out = Slurp(out);
    r.err = Slurp(err);
    fs::remove(out);
    fs::remove(err);
    return r;
  }
  static std::string Slurp(const fs::path& p) {
    std::ifstream in(p);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  }
  fs::path Write(const std::string& name, const std::string& text) const {
    std::ofstream(dir_ / name) << text;
    return dir_ / name;
  }
  static int Lines(const std::string& s) {
    int n = 0;
    for (char c : s) n += c == '\n';
    return n;
  }
  fs::path dir_;
};

// A stand-in for the viewer's bundle (viewer/dist, built by npm): the CLI copies whatever it holds.
fs::path FakeViewerBundle(const fs::path& dir) {
  fs::create_directories(dir / "bundle");
  std::ofstream(dir / "bundle" / "index.html")
      << "<!DOCTYPE html>\n<meta name=\"generator\" content=\"pourplan view\">\n<script "
         "src=\"viewer.js\"></script>\n";
  std::ofstream(dir / "bundle" / "viewer.js") << "// stand-in\n";
  std::ofstream(dir / "bundle" / "viewer.css") << "/* stand-in */\n";
  return dir / "bundle";
}

// data/view.js without its "window.POURPLAN_VIEW = " and ";".
nlohmann::json ViewData(const std::string& js) {
  const std::string prefix = "window.POURPLAN_VIEW = ";
  EXPECT_EQ(js.rfind(prefix, 0), 0u);
  const std::size_t end = js.rfind(';');
  return nlohmann::json::parse(js.substr(prefix.size(), end - prefix.size()));
}

TEST_F(CliTest, QueryPrintsTheContractKeys) {
  const CliRun r = Pourplan("tables query cylinder --theta-deg 90 --volume-ml 300");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* key : {"level_m", "dh_m", "area_m2", "centroid_m", "capacity_m3", "bounding_volume_m3"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_EQ(j["centroid_m"].size(), 2u);
  // A cylinder on its side holding half its volume: the surface is at the axis, the head over
  // the lip is the radius, half the opening is under water.
  EXPECT_NEAR(j["level_m"].get<double>(), 0.0, 3e-4);
  EXPECT_NEAR(j["dh_m"].get<double>(), 0.04, 3e-4);
  EXPECT_NEAR(j["area_m2"].get<double>(), 0.5 * M_PI * 0.04 * 0.04, 2e-5);
  EXPECT_NEAR(j["capacity_m3"].get<double>(), 0.0, 1e-9);
}

TEST_F(CliTest, BuildWritesTablesAndPlotsAndQueryReusesOrRebuilds) {
  const CliRun b = Pourplan("tables build oval -o oval.json --plot plots --slice-cells 64");
  ASSERT_EQ(b.code, 0) << b.err;
  EXPECT_TRUE(fs::exists(dir_ / "oval.json"));
  EXPECT_TRUE(fs::exists(dir_ / "plots" / "oval_area.svg"));
  EXPECT_TRUE(fs::exists(dir_ / "plots" / "oval_dh.svg"));
  const CliRun q =
      Pourplan("tables query oval --theta-deg 100 --volume 1e-4 --tables oval.json --slice-cells 64");
  ASSERT_EQ(q.code, 0) << q.err;
  EXPECT_EQ(q.err, "");
  // Other options than the file was built with: stale, rebuilt in memory, file untouched.
  const auto before = fs::last_write_time(dir_ / "oval.json");
  const CliRun s = Pourplan("tables query oval --theta-deg 100 --volume 1e-4 --tables oval.json");
  ASSERT_EQ(s.code, 0) << s.err;
  EXPECT_NE(s.err.find("stale"), std::string::npos) << s.err;
  EXPECT_EQ(fs::last_write_time(dir_ / "oval.json"), before);
}

TEST_F(CliTest, BadInputIsOneLineExitTwoAndNoOutputFile) {
  Write("bad.yaml",
        "name: bad\nprofile:\n  - [0.04, 0.0]\n  - [0.05, 0.1]\n  - [0.05, 0.08]\nwall_thickness: 0.003\n"
        "base_thickness: 0.004\n");
  const CliRun r = Pourplan("tables build bad.yaml -o out.json --plot plots");
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err,
            "pourplan: error: bad.yaml:5: profile[2]: expected z strictly increasing (greater than 0.1), "
            "found z = 0.08\n");
  EXPECT_FALSE(fs::exists(dir_ / "out.json"));
  EXPECT_FALSE(fs::exists(dir_ / "plots"));

  const CliRun missing = Pourplan("tables build nothere.yaml");
  EXPECT_EQ(missing.code, 2);
  EXPECT_EQ(Lines(missing.err), 1) << missing.err;
  EXPECT_NE(missing.err.find("nothere.yaml: file not found"), std::string::npos);

  const CliRun folder = Pourplan("tables build cylinder -o no/such/dir/t.json");
  EXPECT_EQ(folder.code, 2);
  EXPECT_EQ(folder.err,
            "pourplan: error: -o no/such/dir/t.json: expected a path in an existing folder, found no "
            "folder 'no/such/dir'\n");

  const CliRun angle = Pourplan("tables query cylinder --theta-deg 200 --volume 1e-4");
  EXPECT_EQ(angle.code, 2);
  EXPECT_EQ(angle.err, "pourplan: error: --theta-deg: expected a tilt in [0, 180] degrees, found 200\n");

  const CliRun vol = Pourplan("tables query cylinder --theta-deg 20 --volume-ml 700");
  EXPECT_EQ(vol.code, 2);
  EXPECT_EQ(vol.err,
            "pourplan: error: --volume-ml: expected a volume in [0, 603.186] ml (the container's |B|), "
            "found 700\n");

  const CliRun opt = Pourplan("tables build cylinder --volume-samples 2");
  EXPECT_EQ(opt.code, 2);
  EXPECT_EQ(opt.err, "pourplan: error: --volume-samples: expected 3 to 1001, found 2\n");

  const CliRun usage = Pourplan("tables query cylinder --theta-deg abc --volume 1e-4");
  EXPECT_EQ(usage.code, 2);
  EXPECT_EQ(Lines(usage.err), 1) << usage.err;
}

// Every output is checked before any work, and only regular files are written: a symbolic
// link, a named pipe or a folder where a file goes is refused (the atomic rename would put a
// regular file in its place), and nothing else of the run is written.
TEST_F(CliTest, OutputsAreCheckedBeforeAnyWorkAndOnlyRegularFilesAreWritten) {
  Write("keep.txt", "the user's file\n");
  fs::create_symlink(dir_ / "keep.txt", dir_ / "link.json");
  const CliRun link = Pourplan("tables build cylinder -o link.json --slice-cells 32");
  EXPECT_EQ(link.code, 2);
  EXPECT_EQ(link.err,
            "pourplan: error: -o link.json: expected a regular file or a new path, found a symbolic link\n");
  EXPECT_TRUE(fs::is_symlink(dir_ / "link.json"));
  EXPECT_EQ(Slurp(dir_ / "keep.txt"), "the user's file\n");

  ASSERT_EQ(std::system(("mkfifo '" + (dir_ / "pipe.json").string() + "'").c_str()), 0);
  const CliRun pipe = Pourplan("plan " POURPLAN_DATA_DIR "/scenes/demo.yaml -o pipe.json");
  EXPECT_EQ(pipe.code, 2);
  EXPECT_EQ(pipe.err,
            "pourplan: error: -o pipe.json: expected a regular file or a new path, found a named pipe\n");

  // The plot folder is a file: refused before the tables are built or -o is written.
  const CliRun plot = Pourplan("tables build cylinder -o out.json --plot keep.txt --slice-cells 32");
  EXPECT_EQ(plot.code, 2);
  EXPECT_EQ(plot.err, "pourplan: error: --plot keep.txt: expected a folder or a new path, found a file\n");
  EXPECT_FALSE(fs::exists(dir_ / "out.json"));

  // One of the demo's files is a link: nothing is written, not even the tables.
  fs::create_directories(dir_ / "demo");
  fs::create_symlink(dir_ / "keep.txt", dir_ / "demo" / "report.html");
  const CliRun demo = Pourplan("demo --out demo --dx 0.012");
  EXPECT_EQ(demo.code, 2);
  EXPECT_EQ(demo.err,
            "pourplan: error: --out demo: report.html: expected a regular file or a new path, found a "
            "symbolic link\n");
  EXPECT_FALSE(fs::exists(dir_ / "demo" / "cylinder.tables.json"));
  EXPECT_EQ(Slurp(dir_ / "keep.txt"), "the user's file\n");

  // A container's name goes into file names: one that would leave the folder is refused.
  Write("escape.yaml",
        "name: ../escaped\nprofile:\n  - [0.04, 0.0]\n  - [0.05, 0.1]\nwall_thickness: 0.003\n"
        "base_thickness: 0.004\n");
  const CliRun name = Pourplan("tables build escape.yaml --slice-cells 32");
  EXPECT_EQ(name.code, 2);
  EXPECT_EQ(name.err,
            "pourplan: error: escape.yaml:1: name: expected letters, digits, '_', '-', '.' or '+', starting "
            "with a letter or digit, at most 64 characters, found '../escaped'\n");
  EXPECT_FALSE(fs::exists(dir_.parent_path() / "escaped.tables.json"));
}

TEST_F(CliTest, EverySubcommandAnswersHelp) {
  for (const char* sub : {"tables", "demo", "robot", "simulate", "plan", "validate", "view", "bench",
                          "bench paper", "identify", "model check"}) {
    const CliRun h = Pourplan(std::string(sub) + " --help");
    EXPECT_EQ(h.code, 0) << sub;
    EXPECT_NE(h.out.find("Usage"), std::string::npos) << sub;
  }
  // A bench without its benchmark, or a bad --dx, is a usage error before any work.
  EXPECT_EQ(Pourplan("bench").code, 2);
  const CliRun dx = Pourplan("bench paper --dx 0 -o out");
  EXPECT_EQ(dx.code, 2);
  EXPECT_NE(dx.err.find("--dx: expected a cell size in [0.001, 0.05] m, found 0"), std::string::npos)
      << dx.err;
  EXPECT_FALSE(fs::exists(dir_ / "out"));
  EXPECT_EQ(Pourplan("--help").code, 0);
  EXPECT_EQ(Pourplan("").code, 2);
}

TEST_F(CliTest, AnUnknownCommandIsNamedWithTheChoices) {
  const CliRun top = Pourplan("frobnicate");
  EXPECT_EQ(top.code, 2);
  EXPECT_EQ(top.err,
            "pourplan: error: pourplan: unknown command 'frobnicate', expected one of: tables, demo, robot, "
            "simulate, plan, validate, view, bench, model, identify (see --help)\n");
  const CliRun sub = Pourplan("tables frob");
  EXPECT_EQ(sub.code, 2);
  EXPECT_EQ(sub.err,
            "pourplan: error: pourplan tables: unknown command 'frob', expected one of: build, query (see "
            "--help)\n");
}

TEST_F(CliTest, RobotInfoAndForwardKinematics) {
  const std::string urdf = std::string(POURPLAN_DATA_DIR) + "/robots/panda_like.urdf";
  const CliRun info = Pourplan("robot info " + urdf);
  ASSERT_EQ(info.code, 0) << info.err;
  EXPECT_NE(info.out.find("7 degrees of freedom, chain panda_link0 -> panda_flange"), std::string::npos);
  const CliRun fk = Pourplan("robot fk " + urdf + " --joints 0,0,0,-0.0698,0,0,0");
  ASSERT_EQ(fk.code, 0) << fk.err;
  const auto j = nlohmann::json::parse(fk.out);
  const auto& flange = j["links"]["panda_flange"];
  ASSERT_EQ(flange["position"].size(), 3u);
  ASSERT_EQ(flange["quaternion"].size(), 4u);
  EXPECT_NEAR(j["links"]["panda_link1"]["position"][2].get<double>(), 0.333, 1e-12);
  const CliRun tip = Pourplan("robot fk " + urdf + " --joints 0,0,0,-1 --tip-link panda_link4");
  ASSERT_EQ(tip.code, 0) << tip.err;
  // A shorter chain: 4 degrees of freedom; the links below its tip are still reported, their
  // joints held at rest.
  EXPECT_TRUE(nlohmann::json::parse(tip.out)["links"].contains("panda_link5"));
}

TEST_F(CliTest, RobotBadInput) {
  const std::string urdf = std::string(POURPLAN_DATA_DIR) + "/robots/panda_like.urdf";
  const CliRun n = Pourplan("robot fk " + urdf + " --joints 0,0,0");
  EXPECT_EQ(n.code, 2);
  EXPECT_EQ(n.err, "pourplan: error: --joints: expected 7 joint values for robot 'panda_like', found 3\n");
  const CliRun lim = Pourplan("robot fk " + urdf + " --joints 0,0,0,0.5,0,0,0");
  EXPECT_EQ(lim.code, 2);
  EXPECT_EQ(
      lim.err,
      "pourplan: error: --joints[3]: joint 'panda_joint4' expected within [-3.0718, -0.0698], found 0.5\n");
  const CliRun link = Pourplan("robot info " + urdf + " --tip-link hand");
  EXPECT_EQ(link.code, 2);
  EXPECT_EQ(Lines(link.err), 1);
  EXPECT_NE(link.err.find("tip link 'hand': no such link"), std::string::npos);
  Write("broken.urdf", "<robot name=\"x\">\n  <link name=\"a\">\n</robot>\n");
  const CliRun xml = Pourplan("robot info broken.urdf");
  EXPECT_EQ(xml.code, 2);
  EXPECT_EQ(Lines(xml.err), 1) << xml.err;
  EXPECT_NE(xml.err.find("broken.urdf:3: malformed XML"), std::string::npos) << xml.err;
}

TEST_F(CliTest, SimulateTiltPrintsTheContractKeysAndConservesParticles) {
  const CliRun r = Pourplan(
      "simulate tilt cylinder --fill-fraction 0.4 --to-deg 100 --tilt-seconds 0.3 --hold-seconds 0.05 --dx "
      "0.01 "
      "--out sim --fps 20 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* key :
       {"particles_total", "particles_in_source", "particles_in_target", "particles_spilled",
        "particles_in_solid", "volume_in_source_m3", "steps", "wall_seconds"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_EQ(j["particles_in_source"].get<int>() + j["particles_in_target"].get<int>() +
                j["particles_spilled"].get<int>() + j["particles_in_flight"].get<int>(),
            j["particles_total"].get<int>());
  EXPECT_EQ(j["particles_in_solid"].get<int>(), 0);
  EXPECT_GT(j["steps"].get<int>(), 0);
  // Walls that hold the liquid both ways (the default) never let a cell go; separating ones do.
  EXPECT_EQ(j["separated_cells"].get<long long>(), 0);
  const CliRun sep = Pourplan(
      "simulate tilt cylinder --fill-fraction 0.4 --to-deg 100 --tilt-seconds 0.3 --hold-seconds 0.05 --dx "
      "0.01 --walls separate --json");
  ASSERT_EQ(sep.code, 0) << sep.err;
  EXPECT_GT(nlohmann::json::parse(sep.out)["separated_cells"].get<long long>(), 0);
  const CliRun rough = Pourplan(
      "simulate tilt cylinder --fill-fraction 0.4 --to-deg 100 --tilt-seconds 0.3 --hold-seconds 0.05 --dx "
      "0.01 --wall-friction 0.005 --json");
  ASSERT_EQ(rough.code, 0) << rough.err;
  EXPECT_EQ(nlohmann::json::parse(rough.out)["particles_in_solid"].get<int>(), 0);
  // A shorter step than the default (CFL 4): more steps for the same motion, nothing inside a
  // wall.
  const CliRun plain = Pourplan(
      "simulate tilt cylinder --fill-fraction 0.4 --to-deg 100 --tilt-seconds 0.3 --hold-seconds 0.05 --dx "
      "0.01 --json");
  const CliRun shorter = Pourplan(
      "simulate tilt cylinder --fill-fraction 0.4 --to-deg 100 --tilt-seconds 0.3 --hold-seconds 0.05 --dx "
      "0.01 --cfl 1 --json");
  ASSERT_EQ(plain.code, 0) << plain.err;
  ASSERT_EQ(shorter.code, 0) << shorter.err;
  const auto jp = nlohmann::json::parse(plain.out), jl = nlohmann::json::parse(shorter.out);
  EXPECT_GT(jl["steps"].get<int>(), jp["steps"].get<int>());
  EXPECT_EQ(jl["particles_in_solid"].get<int>(), 0);
  // The fastest 1 % set aside: no more steps, nothing inside a wall.
  const CliRun outliers = Pourplan(
      "simulate tilt cylinder --fill-fraction 0.4 --to-deg 100 --tilt-seconds 0.3 --hold-seconds 0.05 --dx "
      "0.01 --cfl-outliers 0.01 --json");
  ASSERT_EQ(outliers.code, 0) << outliers.err;
  const auto jo = nlohmann::json::parse(outliers.out);
  EXPECT_LE(jo["steps"].get<int>(), jp["steps"].get<int>());
  EXPECT_EQ(jo["particles_in_solid"].get<int>(), 0);
  EXPECT_TRUE(fs::exists(dir_ / "sim" / "steps.csv"));
  EXPECT_TRUE(fs::exists(dir_ / "sim" / "particles_00000.vtk"));
  const std::string vtk = Slurp(dir_ / "sim" / "particles_00000.vtk");
  EXPECT_EQ(vtk.rfind("# vtk DataFile Version 3.0", 0), 0u);
}

TEST_F(CliTest, SimulateBadInput) {
  // Each refused with exit 2 and exactly this line.
  const std::pair<const char*, const char*> refused[] = {
      {"--fill-fraction 1.5", "--fill-fraction: expected a fraction in (0, 1], found 1.5"},
      {"--dx -1", "--dx: expected a cell size > 0 m, found -1"},
      {"--pivot top", "--pivot: expected lip or center, found 'top'"},
      {"--transfer mpm", "--transfer: expected flip or apic, found 'mpm'"},
      {"--walls glue", "--walls: expected hold or separate, found 'glue'"},
      {"--wall-friction -0.5", "--wall-friction: expected a skin-friction coefficient in [0, 1], found -0.5"},
      {"--cfl 0", "--cfl: expected a number of cells in (0, 5], found 0"},
      {"--cfl 6", "--cfl: expected a number of cells in (0, 5], found 6"},
      {"--cfl-outliers 0.5", "--cfl-outliers: expected a share in [0, 0.01], found 0.5"},
      {"--cfl-outliers nan", "--cfl-outliers: expected a share in [0, 0.01], found nan"},
      {"--hold-seconds inf", "--hold-seconds: expected a time in [0, 600] s, found inf"},
  };
  for (const auto& [args, message] : refused) {
    const CliRun x = Pourplan(std::string("simulate tilt cylinder ") + args);
    EXPECT_EQ(x.code, 2) << args;
    EXPECT_EQ(x.err, std::string("pourplan: error: ") + message + "\n");
  }
  // Too fine for the box: the flag and its value, not the library's field.
  const CliRun fine = Pourplan("simulate tilt cylinder --dx 1e-300");
  EXPECT_EQ(fine.code, 2);
  EXPECT_EQ(fine.err.rfind("pourplan: error: --dx 1e-300: expected at most 6e+07 cells in the domain", 0), 0u)
      << fine.err;
  // A tilt in no time: the walls would move faster than any step can follow (it crashed, ran
  // for ever or flung particles at 1e19 m/s). Refused before a step, one line, exit 2.
  for (const char* seconds : {"1e-160", "1e-20", "1e-6"}) {
    const CliRun w =
        Pourplan(std::string("simulate tilt cylinder --fill-fraction 0.5 --to-deg 180 --tilt-seconds ") +
                 seconds + " --hold-seconds 0.00001 --dx 0.01");
    EXPECT_EQ(w.code, 2) << seconds;
    EXPECT_EQ(Lines(w.err), 1) << w.err;
    // Named by the flag that gave the motion, not by the simulator.
    EXPECT_EQ(w.err.rfind("pourplan: error: --tilt-seconds ", 0), 0u) << w.err;
    EXPECT_NE(w.err.find(": a wall moves at"), std::string::npos) << w.err;
    EXPECT_NE(w.err.find("expected at most 20 m/s"), std::string::npos) << w.err;
  }
}

// A pose file that tilts the demo scene's cup to `to_deg` about its lip over the bowl.
std::string TiltOverTheBowl(double to_deg, double seconds, double first_tilt_deg = 0.0) {
  std::string csv = "# the cylinder tipped about its lip over the demo's bowl\nt,x,y,z,qw,qx,qy,qz\n";
  const double ox = 0.49, oz = 0.09, px = 0.53, pz = 0.21;  // origin and lip pivot (y = 0.25)
  for (int i = 0; i <= 100; ++i) {
    const double t = seconds * i / 100.0, s = t / seconds;
    const double theta = (first_tilt_deg + (to_deg - first_tilt_deg) * s * s * (3 - 2 * s)) * M_PI / 180.0;
    const double x = px + (ox - px) * std::cos(theta) + (oz - pz) * std::sin(theta);
    const double z = pz - (ox - px) * std::sin(theta) + (oz - pz) * std::cos(theta);
    char row[200];
    std::snprintf(row, sizeof(row), "%.4f,%.6f,0.25,%.6f,%.9f,0,%.9f,0\n", t, x, z, std::cos(theta / 2),
                  std::sin(theta / 2));
    csv += row;
  }
  return csv;
}

TEST_F(CliTest, SimulateSceneReplaysAPoseFileIntoTheTarget) {
  Write("poses.csv", TiltOverTheBowl(115, 3.0));
  const std::string scene = std::string(POURPLAN_DATA_DIR) + "/scenes/demo.yaml";
  const CliRun r =
      Pourplan("simulate scene " + scene + " --poses poses.csv --dx 0.008 --settle-seconds 0.6 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  const int total = j["particles_total"].get<int>();
  EXPECT_EQ(j["particles_in_source"].get<int>() + j["particles_in_target"].get<int>() +
                j["particles_spilled"].get<int>() + j["particles_in_flight"].get<int>(),
            total);
  EXPECT_EQ(j["particles_in_solid"].get<int>(), 0);
  // Most of the liquid is poured, and most of what is poured lands in the bowl (99 % today at
  // this coarse dx, 96 % with separating walls). Tipped in 1.5 s instead, the stream leaves
  // the lip as a jet and overshoots the bowl with separating walls (58 % lands; 78 % while the
  // walls hold the stream by suction).
  EXPECT_LT(j["fraction_in_source"].get<double>(), 0.1);
  EXPECT_GT(j["fraction_in_target"].get<double>(), 0.7) << r.out;
  EXPECT_NEAR(j["simulated_seconds"].get<double>(), 3.6, 1e-6);
}

TEST_F(CliTest, SimulateSceneBadInput) {
  const std::string scene = std::string(POURPLAN_DATA_DIR) + "/scenes/demo.yaml";
  Write("tilted.csv", TiltOverTheBowl(115, 0.6, 30.0));
  const CliRun t = Pourplan("simulate scene " + scene + " --poses tilted.csv");
  EXPECT_EQ(t.code, 2);
  EXPECT_EQ(t.err,
            "pourplan: error: tilted.csv: first pose: expected the container upright (its axis within 2 deg "
            "of world "
            "z), found it tilted 30 deg\n");
  Write("bad.csv", "t,x,y,z,qw,qx,qy,qz\n0,0,0,0,1,0,0,0\n0.1,0,0,0,1,0,0\n");
  const CliRun b = Pourplan("simulate scene " + scene + " --poses bad.csv");
  EXPECT_EQ(b.code, 2);
  EXPECT_EQ(b.err, "pourplan: error: bad.csv:3: expected 8 values (t,x,y,z,qw,qx,qy,qz), found 7\n");
  const CliRun m = Pourplan("simulate scene " + scene);
  EXPECT_EQ(m.code, 2);
  EXPECT_EQ(Lines(m.err), 1) << m.err;
  EXPECT_NE(m.err.find("--poses"), std::string::npos) << m.err;
  Write("poses.csv", TiltOverTheBowl(115, 0.6));
  const CliRun s = Pourplan("simulate scene " + scene + " --poses poses.csv --settle-seconds -2");
  EXPECT_EQ(s.code, 2);
  EXPECT_EQ(s.err, "pourplan: error: --settle-seconds: expected a time in [0, 600] s, found -2\n");
  const CliRun si = Pourplan("simulate scene " + scene + " --poses poses.csv --settle-seconds inf");
  EXPECT_EQ(si.code, 2);
  EXPECT_EQ(si.err, "pourplan: error: --settle-seconds: expected a time in [0, 600] s, found inf\n");
  // A --dx given as nan or inf is refused, not read as "the scene's dx".
  for (const char* dx : {"nan", "inf"}) {
    const CliRun d = Pourplan("simulate scene " + scene + " --poses poses.csv --dx " + dx);
    EXPECT_EQ(d.code, 2) << dx;
    EXPECT_EQ(Lines(d.err), 1) << d.err;
    EXPECT_EQ(d.err, "pourplan: error: --dx: expected a cell size > 0 m, found " + std::string(dx) + "\n");
  }
}

TEST_F(CliTest, PlanWritesThePlanFileAndAPoseFileTheSimulatorReplays) {
  const std::string scene = std::string(POURPLAN_DATA_DIR) + "/scenes/demo.yaml";
  const CliRun r = Pourplan("plan '" + scene + "' -o plan.json --poses poses.csv");
  ASSERT_EQ(r.code, 0) << r.err << r.out;
  EXPECT_NE(r.out.find("pourplan plan: converged"), std::string::npos) << r.out;
  std::ifstream in(dir_ / "plan.json");
  const auto j = nlohmann::json::parse(in);
  EXPECT_EQ(j["format"], "pourplan.plan/1");
  for (const char* key :
       {"status", "planning_seconds", "joint_names", "times_s", "positions_rad", "container_poses",
        "predicted", "costs", "min_clearance_m", "max_velocity_ratio", "iterations"})
    EXPECT_TRUE(j.contains(key)) << key;
  for (const char* key :
       {"theta_rad", "volume_m3", "v_out_m_s", "area_m2", "landing_m", "poured_m3", "into_target_m3"})
    EXPECT_TRUE(j["predicted"].contains(key)) << key;
  const std::size_t n = j["times_s"].size();
  EXPECT_EQ(n, 100u);
  EXPECT_EQ(j["positions_rad"].size(), n);
  EXPECT_EQ(j["positions_rad"][0].size(), 7u);
  EXPECT_EQ(j["container_poses"][0].size(), 7u);
  EXPECT_EQ(j["predicted"]["theta_rad"].size(), n);
  EXPECT_GE(j["min_clearance_m"].get<double>(), 0.009);
  EXPECT_LE(j["max_velocity_ratio"].get<double>(), 1.0 + 1e-6);
  EXPECT_GT(j["predicted"]["into_target_m3"].get<double>(), 0.0);
  // The pose file replays in the full simulator (a coarse, short check: it loads and runs).
  ASSERT_TRUE(fs::exists(dir_ / "poses.csv"));
  const CliRun sim =
      Pourplan("simulate scene '" + scene + "' --poses poses.csv --dx 0.012 --settle-seconds 0 --json");
  EXPECT_EQ(sim.code, 0) << sim.err;
  // --json: one object with the top-level keys, no per-waypoint arrays.
  const CliRun js = Pourplan("plan '" + scene + "' --json");
  ASSERT_EQ(js.code, 0) << js.err;
  const auto s = nlohmann::json::parse(js.out);
  EXPECT_EQ(s["status"], "converged");
  EXPECT_FALSE(s.contains("positions_rad"));
  EXPECT_TRUE(s.contains("min_clearance_m"));
}

TEST_F(CliTest, PlanBadInputAndInfeasibleScenes) {
  const std::string data = POURPLAN_DATA_DIR;
  auto scene_with = [&](const std::string& name, const std::string& from, const std::string& to) {
    std::ifstream in(data + "/scenes/demo.yaml");
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    for (const std::string rel : {"../robots/", "../containers/"})
      for (auto at = text.find(rel); at != std::string::npos; at = text.find(rel, at))
        text.replace(at, rel.size(), data + "/" + rel.substr(3));
    const auto at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
    return Write(name, text);
  };
  // A bad key's value: exit 2, one line naming the file, the line and the key, no plan file.
  const fs::path bad =
      scene_with("bad.yaml", "  collision_penalty: l1\n", "  collision_penalty: l1\n  goal: pour\n");
  CliRun r = Pourplan("plan '" + bad.string() + "' -o plan.json");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("bad.yaml:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("planner.goal: expected paper or amount, found 'pour'"), std::string::npos) << r.err;
  EXPECT_EQ(Lines(r.err), 1) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "plan.json"));
  // Amount mode needs a volume below the fill.
  const fs::path big = scene_with("big.yaml", "  collision_penalty: l1\n",
                                  "  collision_penalty: l1\n  goal: amount\n  pour: {millilitres: 400}\n");
  r = Pourplan("plan '" + big.string() + "'");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("planner.pour: expected less than the fill (300 ml), found 400 ml"), std::string::npos)
      << r.err;
  // The output may not be the scene itself.
  r = Pourplan("plan '" + bad.string() + "' -o '" + bad.string() + "'");
  EXPECT_EQ(r.code, 2);
  // No model for this liquid: a located error, not a silent default.
  const fs::path syrup = scene_with("syrup.yaml", "  viscosity: 0.001\n", "  viscosity: 0.5\n");
  r = Pourplan("plan '" + syrup.string() + "'");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("liquid.model: expected a reduced model of the source container 'cylinder'"),
            std::string::npos)
      << r.err;
  // A cup caged at the start: exit 1, status infeasible, the constraint named.
  const fs::path caged = scene_with(
      "caged.yaml", "obstacles:\n",
      "obstacles:\n  - {name: cage, type: box, size: [0.4, 0.4, 0.4], pose: {xyz: [0.513, 0.0, 0.677]}}\n");
  r = Pourplan("plan '" + caged.string() + "' -o caged.json");
  EXPECT_EQ(r.code, 1) << r.out << r.err;
  EXPECT_NE(r.out.find("infeasible"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("violated: "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("cage"), std::string::npos) << r.out;
  std::ifstream in(dir_ / "caged.json");
  const auto j = nlohmann::json::parse(in);
  EXPECT_EQ(j["status"], "infeasible");
  EXPECT_FALSE(j["violated"].empty());
}

// A plan replayed in the full simulator on a coarse grid: the report's shares sum to one,
// its time series holds the simulated and the predicted volume, bad plans are refused.
TEST_F(CliTest, ValidateReplaysAPlanAndReportsWhereTheLiquidWent) {
  const std::string scene = std::string(POURPLAN_DATA_DIR) + "/scenes/demo.yaml";
  CliRun r = Pourplan("plan '" + scene + "' -o plan.json");
  ASSERT_EQ(r.code, 0) << r.err << r.out;
  r = Pourplan("validate '" + scene +
               "' plan.json -o report.json --dx 0.012 --settle-seconds 0.3 "
               "--max-settle-seconds 0.3");
  ASSERT_EQ(r.code, 0) << r.err << r.out;
  EXPECT_NE(r.out.find("pourplan validate: quality "), std::string::npos) << r.out;
  std::ifstream in(dir_ / "report.json");
  const auto j = nlohmann::json::parse(in);
  EXPECT_EQ(j["format"], "pourplan.validation/1");
  for (const char* key :
       {"quality", "fraction_in_target", "fraction_spilled", "fraction_in_source", "fraction_in_flight",
        "validation_seconds", "dx_m", "particles_total", "max_volume_error", "spilled", "series"})
    EXPECT_TRUE(j.contains(key)) << key;
  const double sum = j["fraction_in_target"].get<double>() + j["fraction_spilled"].get<double>() +
                     j["fraction_in_source"].get<double>() + j["fraction_in_flight"].get<double>();
  EXPECT_NEAR(sum, 1.0, 1e-9);
  EXPECT_GE(j["quality"].get<double>(), 0.0);
  EXPECT_LE(j["quality"].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(j["dx_m"].get<double>(), 0.012);
  EXPECT_EQ(j["transfer"], "flip");
  EXPECT_EQ(j["walls"], "hold");
  EXPECT_EQ(j["wall_friction"].get<double>(), 0.0);
  EXPECT_EQ(j["cfl"].get<double>(), 4.0);  // fluid::kDefaultCfl
  // Even this coarse grid puts most of the demo's water in the bowl.
  EXPECT_GT(j["quality"].get<double>(), 0.5);
  const auto& series = j["series"];
  ASSERT_GT(series["times_s"].size(), 100u);
  EXPECT_EQ(series["simulated_in_source"].size(), series["times_s"].size());
  EXPECT_EQ(series["predicted_in_source"].size(), series["times_s"].size());
  EXPECT_TRUE(series["predicted_in_source"][0].is_number());
  EXPECT_LE(j["max_volume_error"].get<double>(), 1.0);
  EXPECT_GT(j["max_volume_error"].get<double>(), 0.0);
  // --json: the report without its time series.
  r = Pourplan("validate '" + scene +
               "' plan.json --dx 0.02 --settle-seconds 0 --max-settle-seconds 0 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto brief = nlohmann::json::parse(r.out);
  EXPECT_TRUE(brief.contains("quality"));
  EXPECT_FALSE(brief.contains("series"));
}

// Slow (label slow): an amount plan of the demo scene, validated in the full simulator at
// the scene's dx: what pours lands (nothing spilled; the film down the cup's outside had
// spilled 5.1 % of the fill before the planner knew of it), and the simulator pours the
// request within 3 % of the fill (session 17's model: 192.7 ml, -2.5 %; the same tilt made
// in place pours 201.5 ml, the moving lip holding the rest back: docs/fluid.md).
TEST_F(CliTest, SlowAmountPlanPoursTheRequestAndWhatPoursLands) {
  const std::string data = POURPLAN_DATA_DIR;
  std::string text = Slurp(data + "/scenes/demo.yaml");
  for (std::size_t at = 0; (at = text.find("../", at)) != std::string::npos; at += data.size() + 1)
    text.replace(at, 3, data + "/");
  const std::string goal = "  theta_final_deg: 90.0\n";
  const std::size_t at = text.find(goal);
  ASSERT_NE(at, std::string::npos);
  text.replace(at, goal.size(), "  goal: amount\n  pour: {millilitres: 200}\n");
  Write("amount.yaml", text);
  CliRun r = Pourplan("plan amount.yaml -o plan.json");
  ASSERT_EQ(r.code, 0) << r.err << r.out;
  r = Pourplan("validate amount.yaml plan.json -o report.json");
  ASSERT_EQ(r.code, 0) << r.err << r.out;
  std::ifstream in(dir_ / "report.json");
  const auto j = nlohmann::json::parse(in);
  const double poured = 1.0 - j["fraction_in_source"].get<double>();
  EXPECT_NEAR(poured, 200.0 / 300.0, 0.03) << "share of the fill poured";
  EXPECT_LT(j["fraction_spilled"].get<double>(), 0.005);
  EXPECT_NEAR(j["quality"].get<double>(), poured, 0.005) << "what pours lands in the bowl";
}

TEST_F(CliTest, ValidateBadInput) {
  const std::string data = POURPLAN_DATA_DIR;
  const std::string scene = data + "/scenes/demo.yaml";
  CliRun r = Pourplan("plan '" + scene + "' -o plan.json");
  ASSERT_EQ(r.code, 0) << r.err << r.out;
  auto refused = [&](const std::string& args, const std::string& message) {
    const CliRun x = Pourplan("validate " + args + " -o report.json");
    EXPECT_EQ(x.code, 2) << args << ": " << x.out << x.err;
    EXPECT_EQ(Lines(x.err), 1) << x.err;
    EXPECT_NE(x.err.find(message), std::string::npos) << args << ": " << x.err;
    EXPECT_FALSE(fs::exists(dir_ / "report.json")) << args;
  };
  Write("broken.json", "{\"format\": \"pourplan.plan/1\", ");
  refused("'" + scene + "' broken.json", "broken.json: expected a JSON plan file, found malformed JSON");
  Write("other.json", "{\"format\": \"something/2\"}");
  refused("'" + scene + "' other.json", "other.json: format: expected \"pourplan.plan/1\"");
  refused("'" + scene + "' missing.json", "missing.json: cannot open the plan file");
  // A plan for another scene: the same arm and start, the bowl moved.
  std::ifstream in(scene);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  for (const std::string rel : {"../robots/", "../containers/"})
    for (auto at = text.find(rel); at != std::string::npos; at = text.find(rel, at))
      text.replace(at, rel.size(), data + "/" + rel.substr(3));
  const std::string from = "pose: {xyz: [0.55, 0.25, 0.0]";
  const auto at = text.find(from);
  ASSERT_NE(at, std::string::npos);
  text.replace(at, from.size(), "pose: {xyz: [0.55, 0.30, 0.0]");
  const fs::path moved = Write("moved.yaml", text);
  refused("'" + moved.string() + "' plan.json",
          "plan.json: scene_check.target: the plan was made for a scene whose target differs");
  refused("'" + scene + "' plan.json --dx nan", "--dx: expected a finite number, found nan");
  refused("'" + scene + "' plan.json --dx 1e-9",
          "--dx: expected a cell size in [0.001, 0.05] m, found 1e-09");
  refused("'" + scene + "' plan.json --settle-seconds inf",
          "--settle-seconds: expected a finite number, found inf");
  refused("'" + scene + "' plan.json --wall-friction 2",
          "--wall-friction: expected a skin-friction coefficient in [0, 1], found 2");
  refused("'" + scene + "' plan.json --cfl nan", "--cfl: expected a number of cells in (0, 5], found nan");
  refused("'" + scene + "' plan.json --cfl-outliers -1",
          "--cfl-outliers: expected a share in [0, 0.01], found -1");
  // The report may not overwrite the plan.
  const CliRun same = Pourplan("validate '" + scene + "' plan.json -o plan.json");
  EXPECT_EQ(same.code, 2);
  EXPECT_NE(same.err.find("found an input of this run"), std::string::npos) << same.err;
  std::ifstream plan(dir_ / "plan.json");
  EXPECT_EQ(nlohmann::json::parse(plan)["format"], "pourplan.plan/1");
}

TEST_F(CliTest, DemoPlansAndValidatesOnTheBuiltinScene) {
  // A coarse grid keeps the test short; `make run` uses the scene's own dx.
  setenv("POURPLAN_VIEWER_DIR", FakeViewerBundle(dir_).c_str(), 1);
  const CliRun r = Pourplan("demo --out demo --dx 0.012");
  unsetenv("POURPLAN_VIEWER_DIR");
  ASSERT_EQ(r.code, 0) << r.err << r.out;
  EXPECT_NE(r.out.find("scene 'demo'"), std::string::npos);
  for (const char* file :
       {"cylinder.tables.json", "cylinder_area.svg", "plan.json", "report.json", "report.html"})
    EXPECT_TRUE(fs::exists(dir_ / "demo" / file)) << file;
  EXPECT_NE(r.out.find("[3/4] SQP planner"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("[4/4] validation in the full simulator"), std::string::npos) << r.out;
  std::ifstream in(dir_ / "demo" / "report.json");
  const auto j = nlohmann::json::parse(in);
  EXPECT_EQ(j["format"], "pourplan.validation/1");
  // Even at 12 mm the plan lands most of the water, and the reduced model's volume in the cup
  // follows the simulated one.
  EXPECT_GT(j["quality"].get<double>(), 0.8);
  EXPECT_LT(j["max_volume_error"].get<double>(), 0.12);
  const std::string html = Slurp(dir_ / "demo" / "report.html");
  EXPECT_NE(html.find("<!DOCTYPE html>"), std::string::npos);
  EXPECT_GE(static_cast<int>(std::count(html.begin(), html.end(), '\n')), 10);
  EXPECT_NE(html.find("SQP merit per iteration"), std::string::npos);
  EXPECT_NE(html.find("Where the liquid enters the target"), std::string::npos);
  // The report links to the web viewer's folder the demo wrote beside it, particles included.
  EXPECT_NE(html.find("<a href=\"view/index.html\">"), std::string::npos);
  for (const char* file : {"view/index.html", "view/viewer.js", "view/data/view.js", "view/data/frames.js"})
    EXPECT_TRUE(fs::exists(dir_ / "demo" / file)) << file;
  EXPECT_NE(r.out.find("planning "), std::string::npos);
  const CliRun bad = Pourplan("demo --out demo2 --dx -1");
  EXPECT_EQ(bad.code, 2);
  EXPECT_FALSE(fs::exists(dir_ / "demo2"));
}

TEST_F(CliTest, ViewWritesAFolderTheViewerOpensFromDisk) {
  setenv("POURPLAN_VIEWER_DIR", FakeViewerBundle(dir_).c_str(), 1);
  const std::string scene = std::string(POURPLAN_DATA_DIR) + "/scenes/demo.yaml";
  CliRun r = Pourplan("plan '" + scene + "' -o plan.json");
  ASSERT_EQ(r.code, 0) << r.err;
  r = Pourplan(
      "validate '" + scene +
      "' plan.json -o report.json --dx 0.02 --settle-seconds 0.2 --max-settle-seconds 0.2 --out frames "
      "--fps 1 --view-fps 5 --view-particles 100");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::exists(dir_ / "frames" / "particles.frames"));
  const auto report = nlohmann::json::parse(Slurp(dir_ / "report.json"));
  EXPECT_EQ(report["particle_frames"], "frames/particles.frames");
  // 5 frames per simulated second from t = 0, and the end's state.
  const double simulated = report["simulated_seconds"].get<double>();
  EXPECT_NEAR(report["particle_frames_count"].get<double>(), 2 + std::floor(5 * simulated + 1e-6), 1.0);

  r = Pourplan("view plan.json report.json -o v");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("pourplan view: wrote v"), std::string::npos) << r.out;
  for (const char* f : {"index.html", "viewer.js", "viewer.css", "data/view.js", "data/frames.js"})
    EXPECT_TRUE(fs::exists(dir_ / "v" / f)) << f;
  const auto plan = nlohmann::json::parse(Slurp(dir_ / "plan.json"));
  const auto view = ViewData(Slurp(dir_ / "v" / "data" / "view.js"));
  EXPECT_EQ(view["format"], "pourplan.view/1");
  EXPECT_EQ(view["frames_script"], "data/frames.js");
  std::map<std::string, int> kinds;
  const std::size_t samples = view["times_s"].size();
  EXPECT_GE(samples, static_cast<std::size_t>(30 * plan["duration_s"].get<double>()));
  for (const auto& b : view["bodies"]) {
    ++kinds[b["kind"].get<std::string>()];
    EXPECT_FALSE(b["shapes"].empty()) << b["name"];
    if (b.contains("poses")) {
      EXPECT_EQ(b["poses"].size(), samples) << b["name"];
    }
  }
  EXPECT_EQ(kinds["source"], 1);
  EXPECT_EQ(kinds["target"], 1);
  EXPECT_EQ(kinds["table"], 1);
  EXPECT_GE(kinds["obstacle"], 1);
  EXPECT_GE(kinds["link"], 5);
  // The source's pose at the last sample is the plan's last container pose (forward
  // kinematics of the same waypoints).
  for (const auto& b : view["bodies"]) {
    if (b["kind"] != "source") continue;
    const auto& last = b["poses"].back();
    const auto& planned = plan["container_poses"].back();
    for (int a = 0; a < 3; ++a)
      EXPECT_NEAR(last[static_cast<std::size_t>(a)].get<double>(),
                  planned[static_cast<std::size_t>(a)].get<double>(), 1e-4);
  }
  EXPECT_EQ(view["plan"]["theta_rad"].size(), plan["predicted"]["theta_rad"].size());
  EXPECT_DOUBLE_EQ(view["plan"]["theta_rad"][10].get<double>(),
                   plan["predicted"]["theta_rad"][10].get<double>());
  EXPECT_EQ(view["plan"]["iterations"]["merit"].size(), plan["iterations"].size());
  ASSERT_FALSE(view["plan"]["streams"].empty());
  // Each stream arc ends where the plan says its stream lands.
  for (const auto& s : view["plan"]["streams"]) {
    const auto& landing = plan["predicted"]["landing_m"][s["waypoint"].get<std::size_t>()];
    ASSERT_TRUE(landing.is_array());
    for (int a = 0; a < 3; ++a)
      EXPECT_NEAR(s["points"].back()[static_cast<std::size_t>(a)].get<double>(),
                  landing[static_cast<std::size_t>(a)].get<double>(), 1e-4);
  }
  EXPECT_DOUBLE_EQ(view["validation"]["quality"].get<double>(), report["quality"].get<double>());
  EXPECT_EQ(view["validation"]["series"]["times_s"].size(), report["series"]["times_s"].size());
  const std::string frames = Slurp(dir_ / "v" / "data" / "frames.js");
  EXPECT_EQ(frames.rfind("window.POURPLAN_FRAMES = \"UFBGUkFN", 0), 0u);  // base64 of "PPFRAMES"

  // Without a report: the plan alone, and the frames file of the earlier view is gone.
  r = Pourplan("view plan.json -o v");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto alone = ViewData(Slurp(dir_ / "v" / "data" / "view.js"));
  EXPECT_TRUE(alone["validation"].is_null());
  EXPECT_TRUE(alone["frames_script"].is_null());
  EXPECT_FALSE(fs::exists(dir_ / "v" / "data" / "frames.js"));
  // The default folder: beside the plan, named after it.
  r = Pourplan("view plan.json");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::exists(dir_ / "plan_view" / "index.html"));

  // --serve answers GET for the folder's files, and nothing outside it.
  const std::string port = std::to_string(20000 + getpid() % 20000);
  const std::string serve =
      "cd '" + dir_.string() + "' && ('" POURPLAN_BINARY "' view plan.json -o v --serve --port " + port +
      " > serve.log 2>&1 & pid=$!; sleep 1.5; for p in / /data/view.js /../plan.json /nope; do "
      "exec 3<>/dev/tcp/127.0.0.1/" +
      port +
      "; printf 'GET %s HTTP/1.0\\r\\n\\r\\n' $p >&3; "
      "head -n 1 <&3; exec 3<&-; done; kill -INT $pid; wait $pid; echo exit $?) > http.txt 2>&1";
  std::ofstream(dir_ / "serve.sh") << serve << "\n";
  std::system(("bash '" + (dir_ / "serve.sh").string() + "'").c_str());
  const std::string http = Slurp(dir_ / "http.txt");
  EXPECT_NE(
      http.find("HTTP/1.0 200 OK\r\nHTTP/1.0 200 OK\r\nHTTP/1.0 400 Bad Request\r\nHTTP/1.0 404 Not Found"),
      std::string::npos)
      << http;
  EXPECT_NE(http.find("exit 130"), std::string::npos) << http;
  unsetenv("POURPLAN_VIEWER_DIR");
}

TEST_F(CliTest, ViewBadInput) {
  setenv("POURPLAN_VIEWER_DIR", FakeViewerBundle(dir_).c_str(), 1);
  const std::string scene = std::string(POURPLAN_DATA_DIR) + "/scenes/demo.yaml";
  ASSERT_EQ(Pourplan("plan '" + scene + "' -o plan.json").code, 0);
  auto refused = [&](const std::string& args, const std::string& message, int code = 2) {
    const CliRun r = Pourplan("view " + args);
    EXPECT_EQ(r.code, code) << args << "\n" << r.err;
    EXPECT_EQ(Lines(r.err), 1) << args << "\n" << r.err;
    EXPECT_NE(r.err.find(message), std::string::npos) << args << "\n" << r.err;
  };
  refused("missing.json -o v", "missing.json: file not found");
  Write("notjson.json", "{ nope");
  refused("notjson.json -o v", "notjson.json: expected a JSON plan");
  refused("plan.json plan.json -o v", "plan.json: format: expected \"pourplan.validation/1\"");
  refused("plan.json -o v --frames x.frames", "--frames: expected a validation report beside it");
  refused("plan.json -o v --scene '" + std::string(POURPLAN_DATA_DIR) + "/scenes/bench/afar_oval_water.yaml'",
          "plan.json");
  // A report whose frames file is not one.
  ASSERT_EQ(Pourplan("validate '" + scene +
                     "' plan.json -o report.json --dx 0.02 --settle-seconds 0 "
                     "--max-settle-seconds 0")
                .code,
            0);
  // A report of another plan (the same scene, another duration).
  {
    auto other = nlohmann::json::parse(Slurp(dir_ / "report.json"));
    other["motion_seconds"] = other["motion_seconds"].get<double>() + 1.0;
    Write("other.json", other.dump());
  }
  refused("plan.json other.json -o v", "other.json: motion_seconds: expected the plan's duration");
  {
    auto empty = nlohmann::json::parse(Slurp(dir_ / "report.json"));
    for (auto& series : empty["series"]) series = nlohmann::json::array();
    Write("empty.json", empty.dump());
  }
  refused("plan.json empty.json -o v", "empty.json: series.times_s: expected at least one time");
  Write("bad.frames", "PPFRAMES\x02");
  refused("plan.json report.json -o v --frames bad.frames", "bad.frames: expected a particle frames file");
  refused("plan.json report.json -o v --frames none.frames", "--frames: 'none.frames' is not found");
  // A folder holding someone else's page is not written into.
  fs::create_directories(dir_ / "site");
  Write("site/index.html", "<html>mine</html>");
  refused("plan.json -o site", "site/index.html that is not a pourplan viewer page");
  EXPECT_EQ(Slurp(dir_ / "site" / "index.html"), "<html>mine</html>");
  EXPECT_FALSE(fs::exists(dir_ / "site" / "data"));
  refused("plan.json -o v --serve --port 0", "--port: expected a port in [1, 65535], found 0");
  // No bundle: the command says how to build it.
  setenv("POURPLAN_VIEWER_DIR", (dir_ / "nothing").c_str(), 1);
  refused("plan.json -o v", "the web viewer is not built", 1);
  EXPECT_FALSE(fs::exists(dir_ / "v"));
  unsetenv("POURPLAN_VIEWER_DIR");
}

TEST_F(CliTest, IdentifyShardsMergeIntoTheModelOfOneRun) {
  // Four coarse pours made as two shards, merged: the same model as the whole run makes.
  const std::string common = "identify cylinder --runs 4 --stop-test 2 --dx 0.012 --held-out 0.25";
  ASSERT_EQ(Pourplan(common + " --shard 1/2 -o a.json").code, 0);
  ASSERT_EQ(Pourplan(common + " --shard 2/2 -o b.json").code, 0);
  const CliRun merged =
      Pourplan("identify merge a.json b.json -o merged.yaml --held-out 0.25 --json --plots plots");
  ASSERT_EQ(merged.code, 0) << merged.err;
  const auto j = nlohmann::json::parse(merged.out);
  EXPECT_EQ(j["runs"].get<int>(), 4);
  EXPECT_EQ(j["held_out_runs"].get<int>(), 1);
  for (const char* form : {"paper", "discharge", "lagged"}) {
    EXPECT_TRUE(j["forms"][form].contains("held_out_max_volume_error")) << form;
    // Three training pours are too few for 4 folds of at least 2: no cross-validation.
    EXPECT_FALSE(j["forms"][form].contains("cross_validation_max_volume_error")) << form;
  }
  // The two stop-test pours went through the shards (one each) and were replayed, never fitted.
  EXPECT_EQ(j["stop_test_pours"].get<int>(), 2);
  for (const char* form : {"paper", "discharge", "lagged"}) {
    ASSERT_TRUE(j["forms"][form].contains("stop_test")) << form;
    const auto& st = j["forms"][form]["stop_test"];
    EXPECT_EQ(st["pours"].get<int>(), 2);
    EXPECT_GE(st["max_volume_error"].get<double>(), st["max_final_volume_error"].get<double>() - 1e-12);
    EXPECT_GE(st["max_final_volume_error"].get<double>(),
              st["mean_final_volume_error"].get<double>() - 1e-12);
  }
  EXPECT_NE(Slurp(dir_ / "merged.yaml").find("    stop_test: {pours: 2, max_volume_error: "),
            std::string::npos);
  EXPECT_GE(j["forms"]["lagged"]["lag_seconds"].get<double>(), 0.0);
  EXPECT_EQ(j["forms"]["paper"]["lag_seconds"].get<double>(), 0.0);
  EXPECT_TRUE(fs::exists(dir_ / "plots" / "synthesis_volume.svg"));
  // The model replayed on a shard's recorded pours, pour by pour: each pour's errors are the
  // ones the summary takes its worst and mean from.
  const CliRun replay = Pourplan("model check merged.yaml --samples a.json --json");
  ASSERT_EQ(replay.code, 0) << replay.err;
  const auto rj = nlohmann::json::parse(replay.out);
  for (const char* list : {"pours", "stop_test_pours"}) {
    const auto& l = rj[list];
    ASSERT_EQ(l["per_pour"].size(), l["pours"].get<std::size_t>()) << list;
    ASSERT_GT(l["per_pour"].size(), 0u) << list;
    double worst = 0.0, worst_final = 0.0, mean_final = 0.0;
    for (const auto& p : l["per_pour"]) {
      worst = std::max(worst, std::abs(p["max_volume_error"].get<double>()));
      worst_final = std::max(worst_final, std::abs(p["final_volume_error"].get<double>()));
      mean_final +=
          std::abs(p["final_volume_error"].get<double>()) / static_cast<double>(l["per_pour"].size());
      EXPECT_GE(std::abs(p["max_volume_error"].get<double>()),
                std::abs(p["final_volume_error"].get<double>()) - 1e-12);
      EXPECT_GT(p["peak_rate_deg_s"].get<double>(), 0.0);
      EXPECT_TRUE(p["pivot"] == "lip" || p["pivot"] == "center") << p;
    }
    EXPECT_DOUBLE_EQ(worst, l["max_volume_error"].get<double>()) << list;
    EXPECT_DOUBLE_EQ(worst_final, l["max_final_volume_error"].get<double>()) << list;
    EXPECT_NEAR(mean_final, l["mean_final_volume_error"].get<double>(), 1e-12) << list;
  }
  EXPECT_EQ(rj["stop_test_pours"]["per_pour"][0]["kind"], "stop");
  const CliRun replay_text = Pourplan("model check merged.yaml --samples a.json");
  ASSERT_EQ(replay_text.code, 0) << replay_text.err;
  EXPECT_NE(replay_text.out.find(" deg/s: "), std::string::npos) << replay_text.out;
  const CliRun whole = Pourplan(common + " -o whole.yaml --json");
  ASSERT_EQ(whole.code, 0) << whole.err;
  const auto w = nlohmann::json::parse(whole.out);
  EXPECT_EQ(w["samples"], j["samples"]);
  EXPECT_DOUBLE_EQ(w["forms"]["paper"]["training_r2"].get<double>(),
                   j["forms"]["paper"]["training_r2"].get<double>());
  EXPECT_DOUBLE_EQ(w["forms"]["lagged"]["lag_seconds"].get<double>(),
                   j["forms"]["lagged"]["lag_seconds"].get<double>());
  const std::string model = Slurp(dir_ / "whole.yaml");
  EXPECT_NE(model.find("command: \"pourplan identify cylinder --runs 4"), std::string::npos) << model;
  EXPECT_NE(model.find("fewer than the paper's and the default 127"), std::string::npos);
  // The baseline stays selectable: --use names the form the planner takes.
  const CliRun paper = Pourplan("identify merge a.json b.json -o paper.yaml --held-out 0.25 --use paper");
  ASSERT_EQ(paper.code, 0) << paper.err;
  EXPECT_NE(Slurp(dir_ / "paper.yaml").find("use: paper"), std::string::npos);
  EXPECT_EQ(w["stop_test_pours"].get<int>(), 2);
  EXPECT_DOUBLE_EQ(w["forms"]["lagged"]["stop_test"]["max_volume_error"].get<double>(),
                   j["forms"]["lagged"]["stop_test"]["max_volume_error"].get<double>());
  const CliRun bad = Pourplan("identify merge a.json b.json -o x.yaml --use cubic");
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("--use: expected auto, paper, discharge or lagged, found 'cubic'"),
            std::string::npos)
      << bad.err;
  EXPECT_FALSE(fs::exists(dir_ / "x.yaml"));
}

TEST_F(CliTest, IdentifyBadInput) {
  const CliRun s = Pourplan("identify cylinder --shard 3/2 -o x.json");
  EXPECT_EQ(s.code, 2);
  EXPECT_EQ(s.err,
            "pourplan: error: --shard: expected i/n with 1 <= i <= n <= 100000 (e.g. 3/8), found '3/2'\n");
  const CliRun l = Pourplan("identify cylinder --liquid lava -o m.yaml");
  EXPECT_EQ(l.code, 2);
  EXPECT_NE(l.err.find("lava: file not found, expected a liquid file or a built-in name (viscous, water)"),
            std::string::npos)
      << l.err;
  const CliRun st = Pourplan("identify cylinder --stop-test 21 -o m.yaml");
  EXPECT_EQ(st.code, 2);
  EXPECT_NE(st.err.find("--stop-test: expected 0 to 20 pours of the standing stop test, found 21"),
            std::string::npos)
      << st.err;
  const CliRun o = Pourplan("identify cylinder");
  EXPECT_EQ(o.code, 2);
  EXPECT_NE(o.err.find("-o: expected the model file to write"), std::string::npos) << o.err;
  Write("bad.json", "{\"schema\": \"other\"}");
  const CliRun m = Pourplan("identify merge bad.json -o m.yaml");
  EXPECT_EQ(m.code, 2);
  EXPECT_NE(m.err.find("bad.json: schema: expected pourplan.samples/1"), std::string::npos) << m.err;
  EXPECT_FALSE(fs::exists(dir_ / "m.yaml"));
}

TEST_F(CliTest, ModelCheckComparesTheModelWithTheSimulatorOnATiltFile) {
  // A pour and stop with the shipped cylinder model, simulated coarsely (dx 12 mm) for CI:
  // both pour, both stop after the return, and the numbers hang together. Held at 95 deg
  // some liquid is left for the return to stop (at 105 deg session 31's model empties the cup
  // during the hold, and its stream ends with it, at 1.30 s).
  Write("stop.csv", "# tilt, hold, back upright\nt,theta_deg\n0,0\n0.7,95\n1.3,95\n1.9,0\n");
  const std::string model = std::string(POURPLAN_DATA_DIR) + "/models/cylinder_water.yaml";
  const CliRun r =
      Pourplan("model check " + model + " --tilt stop.csv --fill-fraction 0.6 --dx 0.012 --json --plot p");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  const double fill = j["fill_m3"].get<double>(), sim = j["simulated_poured_m3"].get<double>(),
               pred = j["predicted_poured_m3"].get<double>();
  EXPECT_GT(sim, 0.2 * fill);
  EXPECT_LT(sim, fill);
  EXPECT_GT(pred, 0.2 * fill);
  EXPECT_LE(pred, fill);
  // The signed errors are the model minus the simulator of the volume left.
  EXPECT_NEAR(j["final_volume_error"].get<double>(), (sim - pred) / fill, 1e-9);
  EXPECT_GE(std::abs(j["max_volume_error"].get<double>()),
            std::abs(j["final_volume_error"].get<double>()) - 1e-12);
  for (const char* key : {"stop_seconds_simulated", "stop_seconds_predicted"}) {
    ASSERT_TRUE(j[key].is_number()) << key;
    EXPECT_GT(j[key].get<double>(), 1.3) << key;  // after the return began
    EXPECT_LT(j[key].get<double>(), 2.4) << key;
  }
  EXPECT_FALSE(j["still_flowing"].get<bool>());
  EXPECT_TRUE(fs::exists(dir_ / "p" / "volume.svg"));
  const CliRun text = Pourplan("model check " + model + " --tilt stop.csv --fill-ml 100 --dx 0.02");
  ASSERT_EQ(text.code, 0) << text.err;
  EXPECT_NE(text.out.find("the flow stopped: simulated "), std::string::npos) << text.out;
}

TEST_F(CliTest, ModelCheckBadInput) {
  const std::string model = std::string(POURPLAN_DATA_DIR) + "/models/cylinder_water.yaml";
  Write("ok.csv", "t,theta_deg\n0,0\n1,100\n");
  Write("header.csv", "time,theta\n0,0\n1,100\n");
  Write("back.csv", "t,theta_deg\n0,0\n1,100\n1,90\n");
  Write("start.csv", "t,theta_deg\n0,20\n1,100\n");
  Write("range.csv", "t,theta_deg\n0,0\n1,200\n");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"--tilt header.csv --fill-fraction 0.5",
       "header.csv:1: header: expected 't,theta_deg', found 'time,theta'"},
      {"--tilt back.csv --fill-fraction 0.5", "back.csv:4: t: expected a time after 1 s, found 1"},
      {"--tilt start.csv --fill-fraction 0.5", "start.csv:2: theta_deg: expected 0 in the first row"},
      {"--tilt range.csv --fill-fraction 0.5",
       "range.csv:3: theta_deg: expected a tilt in [0, 180] deg, found 200"},
      {"--tilt ok.csv", "expected one of --fill-fraction or --fill-ml"},
      {"--tilt ok.csv --fill-fraction 0.5 --fill-ml 100", "expected one of --fill-fraction or --fill-ml"},
      {"--tilt ok.csv --fill-fraction 1.5", "--fill-fraction: expected a share of the container in (0, 1]"},
      {"--tilt ok.csv --fill-fraction 0.5 --pivot rim", "--pivot: expected lip or center, found 'rim'"},
      {"--tilt ok.csv --fill-fraction 0.5 --dx 0", "--dx: simulator options: dx"},
      {"--tilt ok.csv --fill-fraction 0.5 --container oval", "--container oval: expected the geometry"},
      {"--tilt missing.csv --fill-fraction 0.5", "missing.csv"},
  };
  for (const auto& [args, message] : cases) {
    const CliRun r = Pourplan("model check " + model + " " + args);
    EXPECT_EQ(r.code, 2) << args;
    EXPECT_EQ(Lines(r.err), 1) << args << ": " << r.err;
    EXPECT_NE(r.err.find(message), std::string::npos) << args << ": " << r.err;
  }
  EXPECT_EQ(Pourplan("model").code, 2);
}

}  // namespace
