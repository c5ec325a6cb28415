#include "mvtrack/io/camera_poses.h"

#include <cmath>
#include <sstream>

#include <gtest/gtest.h>

#include "mvtrack/io/rig_cameras.h"
#include "mvtrack/io/scene_config.h"
#include "mvtrack/util/error.h"

namespace mvtrack {
namespace {

constexpr const char* kPosesYaml = R"(table-side:
  x: 3.0123
  y: -1.02
  z: 2.01
  a_pan: -1.5707963267948966
  a_tilt: -0.4487989505128276
  a_roll: 0.001
ceiling:
  x: 0
  y: 0
  z: 5
  a_pan: 0
  a_tilt: -1.5707963267948966
  a_roll: 1.5707963267948966
table-offsets-to-correct-position:
  table_x: 0.012
  table_y: -0.034
  counter_x: 0.0
  counter_y: 0.021
)";

TEST(CameraPoses, ReadsTsdLayout) {
  std::istringstream in(kPosesYaml);
  const CameraPoses poses = ReadCameraPoses(in, "poses.yaml");
  ASSERT_EQ(poses.cameras.size(), 2u);
  EXPECT_EQ(poses.cameras[0].camera, "table-side");
  const TsdPose* side = poses.Find("table-side");
  ASSERT_NE(side, nullptr);
  EXPECT_DOUBLE_EQ(side->x, 3.0123);
  EXPECT_DOUBLE_EQ(side->tilt, -0.4487989505128276);
  EXPECT_DOUBLE_EQ(side->roll, 0.001);
  EXPECT_DOUBLE_EQ(poses.Find("ceiling")->z, 5.0);
  ASSERT_EQ(poses.offsets.size(), 2u);
  EXPECT_EQ(poses.offsets[0].group, "table");
  EXPECT_DOUBLE_EQ(poses.FindOffset("table")->dy_m, -0.034);
  EXPECT_DOUBLE_EQ(poses.FindOffset("counter")->dy_m, 0.021);
  EXPECT_EQ(poses.FindOffset("origin"), nullptr);
}

TEST(CameraPoses, RoundTripIsExact) {
  CameraPoses poses;
  poses.cameras.push_back({"front", TsdPose{0.5 + 1e-13, -2.5, 3.0, -M_PI / 12, -M_PI / 4, 1e-17}});
  poses.cameras.push_back({"back", TsdPose{0.1, 2.5 / 3.0, 3.0, M_PI, -M_PI / 4, 0.0}});
  poses.offsets.push_back({"table", 0.1, -1.0 / 7.0});
  std::stringstream ss;
  WriteCameraPoses(ss, poses);
  EXPECT_NE(ss.str().find("x: 0.50000000000010003"), std::string::npos) << ss.str();  // 17 digits
  const CameraPoses back = ReadCameraPoses(ss, "roundtrip.yaml");
  ASSERT_EQ(back.cameras.size(), 2u);
  for (size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(back.cameras[i].camera, poses.cameras[i].camera);
    const TsdPose& a = back.cameras[i].pose;
    const TsdPose& b = poses.cameras[i].pose;
    EXPECT_EQ(a.x, b.x);
    EXPECT_EQ(a.y, b.y);
    EXPECT_EQ(a.z, b.z);
    EXPECT_EQ(a.pan, b.pan);
    EXPECT_EQ(a.tilt, b.tilt);
    EXPECT_EQ(a.roll, b.roll);
  }
  ASSERT_EQ(back.offsets.size(), 1u);
  EXPECT_EQ(back.offsets[0].dy_m, -1.0 / 7.0);
}

TEST(CameraPoses, FileRoundTrip) {
  const auto path = std::filesystem::temp_directory_path() / "mvtrack_camera_poses_test" / "p.cameraposes.yaml";
  std::istringstream in(kPosesYaml);
  const CameraPoses poses = ReadCameraPoses(in, "poses.yaml");
  WriteCameraPoses(path, poses);
  const CameraPoses back = ReadCameraPoses(path);
  EXPECT_EQ(back.cameras.size(), 2u);
  EXPECT_EQ(back.Find("table-side")->x, 3.0123);
  std::filesystem::remove_all(path.parent_path());
}

TEST(MakeCameras, UsesConfigIntrinsicsAndPoseOrder) {
  const RigConfig config = BuiltinTsdConfig();
  std::istringstream in(kPosesYaml);
  const CameraPoses poses = ReadCameraPoses(in, "poses.yaml");
  const std::vector<Camera> cameras = MakeCameras(config.scene, poses);
  ASSERT_EQ(cameras.size(), 2u);  // the config's other four cameras have no pose
  EXPECT_EQ(cameras[0].name(), "table-side");
  EXPECT_EQ(cameras[1].name(), "ceiling");
  EXPECT_DOUBLE_EQ(cameras[1].intrinsics().fx, 750.0);
  EXPECT_DOUBLE_EQ(cameras[1].intrinsics().k1, 0.0903886121);
  EXPECT_TRUE(cameras[0].centre_in_world().isApprox(Eigen::Vector3d(3.0123, -1.02, 2.01)));
  // The ceiling camera looks straight down: the origin projects near the image centre.
  const auto pixel = cameras[1].ProjectWorld(Eigen::Vector3d::Zero());
  ASSERT_TRUE(pixel.has_value());
  EXPECT_NEAR(pixel->x(), 640.0, 1e-9);
  EXPECT_NEAR(pixel->y(), 360.0, 1e-9);
}

TEST(MakeCameras, UnknownCameraNamesTheFileLineAndCamera) {
  const RigConfig config = BuiltinTsdConfig();
  std::istringstream in("kitchen-door:\n  x: 0\n  y: 0\n  z: 2\n  a_pan: 0\n  a_tilt: 0\n  a_roll: 0\n");
  const CameraPoses poses = ReadCameraPoses(in, "poses.yaml");
  try {
    MakeCameras(config.scene, poses);
    FAIL() << "no error";
  } catch (const ParseError& e) {
    EXPECT_NE(std::string(e.what()).find("poses.yaml:1: "), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("'kitchen-door'"), std::string::npos) << e.what();
  }
}

struct BrokenInput {
  const char* name;
  const char* yaml;
  int line;
  const char* fragment;
};

TEST(CameraPoses, BrokenInputsNameFileAndLine) {
  const std::vector<BrokenInput> cases = {
      {"empty file", "", 0, "empty file"},
      {"truncated", "cam:\n  x: 1\n  y: [2\n", -1, "invalid YAML"},
      {"wrong nesting", "cam:\n  - 1\n  - 2\n", 2, "cam"},
      {"string where a number belongs", "cam:\n  x: one\n  y: 0\n  z: 0\n  a_pan: 0\n  a_tilt: 0\n  a_roll: 0\n", 2,
       "cam.x"},
      {"NaN", "cam:\n  x: .nan\n  y: 0\n  z: 0\n  a_pan: 0\n  a_tilt: 0\n  a_roll: 0\n", 2, "finite"},
      {"missing field", "cam:\n  x: 0\n  y: 0\n  z: 0\n  a_pan: 0\n  a_tilt: 0\n", 2, "cam.a_roll"},
      {"unknown field", "cam:\n  x: 0\n  y: 0\n  z: 0\n  a_pan: 0\n  a_tilt: 0\n  a_roll: 0\n  a_yaw: 0\n", 8,
       "a_yaw"},
      {"offset without partner", "table-offsets-to-correct-position:\n  table_x: 0.1\n", 2, "table_y"},
      {"offset key", "table-offsets-to-correct-position:\n  table_z: 0.1\n", 2, "table_z"},
  };
  for (const auto& c : cases) {
    std::istringstream in(c.yaml);
    try {
      ReadCameraPoses(in, "bad.cameraposes.yaml");
      ADD_FAILURE() << c.name << ": no error";
    } catch (const ParseError& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find("bad.cameraposes.yaml"), std::string::npos) << c.name << ": " << msg;
      if (c.line > 0) {
        EXPECT_EQ(e.line(), c.line) << c.name << ": " << msg;
      }
      if (c.line < 0) {
        EXPECT_GT(e.line(), 0) << c.name << ": " << msg;
      }
      EXPECT_NE(msg.find(c.fragment), std::string::npos) << c.name << ": " << msg;
    }
  }
}

}  // namespace
}  // namespace mvtrack
