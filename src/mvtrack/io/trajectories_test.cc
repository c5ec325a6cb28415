#include "mvtrack/io/trajectories.h"

#include <cstdlib>
#include <sys/wait.h>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <limits>

#include <unistd.h>

#include <gtest/gtest.h>

#include "mvtrack/util/error.h"

namespace mvtrack {
namespace {

std::vector<Tracklet> RandomTracklets(unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> pos(-2.0, 2.0), var(1e-6, 1e-2);
  std::vector<Tracklet> tracklets;
  const std::vector<std::string> names = {"plate", "utensil, pasta", "salt/sugar", "glass--wine"};
  for (int i = 0; i < 4; ++i) {
    Tracklet t;
    t.id = i;
    t.class_name = names[i];
    for (int f = 10 * i; f < 10 * i + 25; f += 1 + i) {
      TrajectoryPoint p;
      p.frame = f;
      p.position_in_world = Eigen::Vector3d(pos(rng), pos(rng), pos(rng));
      Eigen::Matrix3d a = Eigen::Matrix3d::Random() * 0.01;
      const Eigen::Matrix3d c = a * a.transpose() + var(rng) * Eigen::Matrix3d::Identity();
      p.covariance_m2 = c + c.transpose();  // exactly symmetric: the CSV stores one triangle
      p.num_cameras = f % 4;
      t.points.push_back(p);
    }
    tracklets.push_back(t);
  }
  tracklets[0].points[0].covariance_m2(0, 0) = 1e-5;  // PyYAML reads "1e-05" as a string
  return tracklets;
}

void ExpectSame(const std::vector<Tracklet>& a, const std::vector<Tracklet>& b, bool with_cameras) {
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].id, b[i].id);
    EXPECT_EQ(a[i].class_name, b[i].class_name);
    ASSERT_EQ(a[i].points.size(), b[i].points.size());
    for (size_t k = 0; k < a[i].points.size(); ++k) {
      const auto& p = a[i].points[k];
      const auto& q = b[i].points[k];
      EXPECT_EQ(p.frame, q.frame);
      EXPECT_EQ(p.position_in_world, q.position_in_world);  // exact digits
      EXPECT_EQ(p.covariance_m2, q.covariance_m2);
      if (with_cameras) {
        EXPECT_EQ(p.num_cameras, q.num_cameras);
      }
    }
  }
}

TEST(TsdTrajectories, YamlRoundTripIsExact) {
  const auto tracklets = RandomTracklets(5);
  std::stringstream ss;
  WriteTsdTrajectories(ss, tracklets);
  ExpectSame(tracklets, ReadTsdTrajectories(ss, "t.yaml"), /*with_cameras=*/false);
}

TEST(TsdTrajectories, ReadsReferenceLayout) {
  std::istringstream in(R"(- - plate
  - - - 12
      - [0.5, -1.25, 0.73]
      - [[0.0001, 0.0, 0.0], [0.0, 0.0001, 0.0], [0.0, 0.0, 0.0004]]
    - [13, [0.5, -1.0, 0.75], [[1.0e-04, 0, 0], [0, 1.0e-04, 0], [0, 0, 2.5e-04]]]
- [cup-coffee, []]
)");
  const auto t = ReadTsdTrajectories(in, "ref.yaml");
  ASSERT_EQ(t.size(), 2u);
  EXPECT_EQ(t[1].id, 1);
  EXPECT_EQ(t[1].class_name, "cup-coffee");
  EXPECT_TRUE(t[1].points.empty());
  ASSERT_EQ(t[0].points.size(), 2u);
  EXPECT_EQ(t[0].points[0].frame, 12);
  EXPECT_EQ(t[0].points[0].position_in_world, Eigen::Vector3d(0.5, -1.25, 0.73));
  EXPECT_EQ(t[0].points[0].covariance_m2(2, 2), 0.0004);
  EXPECT_EQ(t[0].points[1].covariance_m2(2, 2), 2.5e-4);
}

TEST(TsdTrajectories, PyYamlReadsTheOutput) {
  const auto dir = std::filesystem::temp_directory_path() / "mvtrack_trajectories_pyyaml";
  const auto tracklets = RandomTracklets(9);
  WriteTsdTrajectories(dir / "t.3dtrajetories.yaml", tracklets);
  double sum = 0;
  for (const auto& t : tracklets)
    for (const auto& p : t.points) sum += p.frame + p.position_in_world.sum() + p.covariance_m2.sum();
  // Every number must load as a number (not a string), and the values must agree.
  const std::string script = dir.string() + "/check.py";
  std::ofstream(script) << "import sys\n"
                           "try:\n"
                           "  import yaml\n"
                           "except ImportError:\n"
                           "  sys.exit(3)\n"
                           "d = yaml.safe_load(open(sys.argv[1]))\n"
                           "s = 0.0\n"
                           "for cls, pts in d:\n"
                           "  assert isinstance(cls, str)\n"
                           "  for f, x, c in pts:\n"
                           "    assert isinstance(f, int)\n"
                           "    vals = list(x) + [v for row in c for v in row]\n"
                           "    assert all(isinstance(v, (int, float)) for v in vals), vals\n"
                           "    s += f + sum(vals)\n"
                           "assert [t[0] for t in d] == ['plate', 'utensil, pasta', 'salt/sugar', 'glass--wine']\n"
                           "open(sys.argv[2], 'w').write(repr(s))\n";
  const std::string out = dir.string() + "/sum.txt";
  const int status =
      std::system(("python3 " + script + " " + (dir / "t.3dtrajetories.yaml").string() + " " + out + " 2>&1").c_str());
  if (status == -1 || !WIFEXITED(status) || WEXITSTATUS(status) == 127 || WEXITSTATUS(status) == 3) {
    std::filesystem::remove_all(dir);
    GTEST_SKIP() << "python3 with PyYAML not found";
  }
  ASSERT_EQ(WEXITSTATUS(status), 0) << "PyYAML could not read the file";
  double py_sum = 0;
  std::ifstream(out) >> py_sum;
  EXPECT_NEAR(py_sum, sum, 1e-9 * std::abs(sum));
  std::filesystem::remove_all(dir);
}

TEST(TrajectoriesCsv, RoundTripQuotesClassNames) {
  const auto tracklets = RandomTracklets(3);
  std::stringstream ss;
  WriteTrajectoriesCsv(ss, tracklets, 30.0);
  const std::string text = ss.str();
  EXPECT_EQ(text.substr(0, text.find('\n')),
            "tracklet_id,class,frame,t_s,x_m,y_m,z_m,cov_xx,cov_xy,cov_xz,cov_yy,cov_yz,cov_zz,num_cameras");
  EXPECT_NE(text.find("1,\"utensil, pasta\",10,0.3333333333333333,"), std::string::npos);
  ExpectSame(tracklets, ReadTrajectoriesCsv(ss, "t.csv"), /*with_cameras=*/true);
}

TEST(Trajectories, ReadByExtension) {
  const auto dir = std::filesystem::temp_directory_path() / "mvtrack_trajectories_ext";
  const auto tracklets = RandomTracklets(4);
  WriteTsdTrajectories(dir / "a.3dtrajetories.yaml", tracklets);
  WriteTrajectoriesCsv(dir / "a.3dtrajetories.csv", tracklets, 30.0);
  ExpectSame(tracklets, ReadTrajectories(dir / "a.3dtrajetories.yaml"), false);
  ExpectSame(tracklets, ReadTrajectories(dir / "a.3dtrajetories.csv"), true);
  EXPECT_THROW(ReadTrajectories(dir / "a.txt"), FileError);
  EXPECT_THROW(ReadTrajectories(dir / "missing.csv"), FileError);
  std::filesystem::remove_all(dir);
}

struct BrokenInput {
  const char* name;
  std::string text;
  int line;  // -1: any line > 0; 0: none
  const char* fragment;
};

void ExpectBroken(const std::vector<BrokenInput>& cases, bool csv) {
  for (const auto& c : cases) {
    std::istringstream in(c.text);
    try {
      if (csv) {
        ReadTrajectoriesCsv(in, "bad.trajectories");
      } else {
        ReadTsdTrajectories(in, "bad.trajectories");
      }
      ADD_FAILURE() << c.name << ": no error";
    } catch (const ParseError& e) {
      const std::string msg = e.what();
      EXPECT_EQ(msg.rfind("bad.trajectories", 0), 0u) << c.name << ": " << msg;
      if (c.line > 0) {
        EXPECT_EQ(e.line(), c.line) << c.name << ": " << msg;
      } else if (c.line < 0) {
        EXPECT_GT(e.line(), 0) << c.name << ": " << msg;
      }
      EXPECT_NE(msg.find(c.fragment), std::string::npos) << c.name << ": " << msg;
    }
  }
}

constexpr const char* kCov = "[[1, 0, 0], [0, 1, 0], [0, 0, 1]]";

TEST(TsdTrajectories, BrokenInputsNameFileAndLine) {
  const std::string ok = std::string("- - plate\n  - - [1, [0, 0, 0], ") + kCov + "]\n";
  ExpectBroken({
                   {"empty file", "", 0, "empty file"},
                   {"truncated file", ok.substr(0, ok.size() - 12), -1, "invalid YAML"},
                   {"top level is a map", "plate: []\n", 1, "top level"},
                   {"wrong nesting: point is a number", "- - plate\n  - [5]\n", 2, "point"},
                   {"string where a number belongs",
                    std::string("- - plate\n  - - [1, [0, abc, 0], ") + kCov + "]\n", 2, "position"},
                   {"NaN", std::string("- - plate\n  - - [1, [0, .nan, 0], ") + kCov + "]\n", 2, "finite"},
                   {"fractional frame", std::string("- - plate\n  - - [1.5, [0, 0, 0], ") + kCov + "]\n", 2, "frame"},
                   {"negative variance", "- - plate\n  - - [1, [0, 0, 0], [[-1, 0, 0], [0, 1, 0], [0, 0, 1]]]\n", 2,
                    "non-negative"},
                   {"covariance 2 rows", "- - plate\n  - - [1, [0, 0, 0], [[1, 0, 0], [0, 1, 0]]]\n", 2, "covariance"},
                   {"frames not increasing", ok + "    - [1, [0, 0, 0], " + kCov + "]\n", 3, "tracklet 0 (plate)"},
               },
               /*csv=*/false);
}

TEST(TrajectoriesCsv, BrokenInputsNameFileAndLine) {
  const std::string header = "tracklet_id,class,frame,t_s,x_m,y_m,z_m,cov_xx,cov_xy,cov_xz,cov_yy,cov_yz,cov_zz,num_cameras\n";
  const std::string row = "0,plate,3,0.1,1,2,3,1,0,0,1,0,1,2\n";
  ExpectBroken({
                   {"empty file", "", 0, "empty file"},
                   {"wrong header", "id,class\n", 1, "header"},
                   {"truncated file", header + row + "0,plate,4,0.13,1,2", 3, "fields"},
                   {"string where a number belongs", header + "0,plate,3,0.1,1,two,3,1,0,0,1,0,1,2\n", 2, "y_m"},
                   {"NaN", header + "0,plate,3,0.1,nan,2,3,1,0,0,1,0,1,2\n", 2, "finite"},
                   {"unterminated quote", header + "0,\"plate,3,0.1,1,2,3,1,0,0,1,0,1,2\n", 2, "unterminated"},
                   {"class changes", header + row + "0,cup,4,0.1,1,2,3,1,0,0,1,0,1,2\n", 3, "changes class"},
                   {"negative cameras", header + "0,plate,3,0.1,1,2,3,1,0,0,1,0,1,-2\n", 2, "num_cameras"},
               },
               /*csv=*/true);
}

TEST(TrajectoryWriters, RefuseNonFiniteValuesNamingTrackletAndFrameAndWriteNothing) {
  std::vector<Tracklet> tracklets = RandomTracklets(5);
  tracklets[2].points[3].covariance_m2(1, 2) = std::numeric_limits<double>::quiet_NaN();
  const int frame = tracklets[2].points[3].frame;
  const std::string expected = fmt::format("tracklet 2 (salt/sugar), frame {}: non-finite covariance", frame);
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("mvtrack_nonfinite_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  for (const char* name : {"t.3dtrajetories.yaml", "t.3dtrajetories.csv"}) {
    const std::filesystem::path path = dir / name;
    try {
      if (path.extension() == ".csv") WriteTrajectoriesCsv(path, tracklets, 30.0);
      else WriteTsdTrajectories(path, tracklets);
      ADD_FAILURE() << "no error for " << name;
    } catch (const DataError& e) {
      EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
    }
    EXPECT_FALSE(std::filesystem::exists(path)) << name;
  }
  EXPECT_TRUE(std::filesystem::is_empty(dir));  // no temporary file left behind either
  tracklets[2].points[3].covariance_m2(1, 2) = 0.0;
  tracklets[1].points[0].position_in_world.x() = -std::numeric_limits<double>::infinity();
  try {
    CheckFiniteTracklets(tracklets);
    ADD_FAILURE() << "no error";
  } catch (const DataError& e) {
    EXPECT_NE(std::string(e.what()).find(fmt::format("tracklet 1 (utensil, pasta), frame {}: non-finite position "
                                                     "(-inf, ",
                                                     tracklets[1].points[0].frame)),
              std::string::npos)
        << e.what();
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace mvtrack
