// Reference readers on real Motive exports (tests/data/motive/, source named in its README)
// and on malformed files, whose errors must name the file, line and column.

#include <cmath>
#include <filesystem>
#include <sstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "mvtrack/io/reference_trajectories.h"
#include "mvtrack/util/error.h"

namespace mvtrack {
namespace {

namespace fs = std::filesystem;

fs::path MotiveData(const std::string& name) { return fs::path(MVTRACK_SOURCE_DIR) / "tests/data/motive" / name; }

// The message of the ParseError `read` throws.
template <typename F>
std::string ParseErrorOf(F read) {
  try {
    read();
  } catch (const ParseError& e) {
    return e.what();
  }
  return "no ParseError";
}

// A small Motive 2.x-style export: 2 rigid bodies, the second with a dropout in frame 1.
std::string SmallMotive(const std::string& units = "Millimeters", const std::string& cell = "3.000000") {
  return "Format Version,1.23,Take Name,t,Take Notes,,Capture Frame Rate,120.000000,Export Frame Rate,120.000000,"
         "Capture Start Time,2024-01-01 10.00.00.000 AM,Total Exported Frames,3,Rotation Type,Quaternion,"
         "Length Units," + units + ",Coordinate Space,Global\n"
         "\n"
         ",Type,Rigid Body,Rigid Body,Rigid Body,Rigid Body,Rigid Body,Rigid Body,Rigid Body,Rigid Body,Rigid Body,"
         "Rigid Body,Rigid Body,Rigid Body,Rigid Body,Rigid Body\n"
         ",Name,cup,cup,cup,cup,cup,cup,cup,bowl,bowl,bowl,bowl,bowl,bowl,bowl\n"
         ",ID,1,1,1,1,1,1,1,2,2,2,2,2,2,2\n"
         ",,Rotation,Rotation,Rotation,Rotation,Position,Position,Position,Rotation,Rotation,Rotation,Rotation,"
         "Position,Position,Position\n"
         "Frame,Time (Seconds),X,Y,Z,W,X,Y,Z,X,Y,Z,W,X,Y,Z\n"
         "0,0.000000,0,0,0,1,1000.0,2000.0,3000.0,0,0,0,1,10,20,30\n"
         "1,0.008333,0,0,0,1,1001.0,2000.0," + cell + ",,,,,,,\n"
         "2,0.016667,0,0,0,1,1002.0,2000.0,3000.0,0,0,0,1,12,20,30\n";
}

TEST(MotiveCsv, ReadsTheRealMotive3RigidBodyExport) {
  const ReferenceTrajectories r =
      ReadReferenceTrajectories(MotiveData("motive3_rigid_bodies_format1.27.csv"), ReferenceFrameOptions(), 30.0);
  EXPECT_EQ(r.format, "motive");
  EXPECT_EQ(r.header.at("Format Version"), "1.27");
  EXPECT_EQ(r.header.at("Take Name"), "test_file");
  EXPECT_EQ(r.header.at("Rotation Type"), "Quaternion");
  EXPECT_EQ(r.header.at("Length Units"), "Millimeters");
  EXPECT_EQ(r.header.at("Capture Start Time"), "2026-11-16 01.23.04.384 DU.");
  EXPECT_DOUBLE_EQ(r.rate_hz, 200.0);
  ASSERT_EQ(r.bodies.size(), 6u);
  const std::vector<std::string> names = {"Quest Pro", "Zoltan Quest Pro", "pingpongball", "Thumb", "Index", "Rigid Body 002"};
  for (size_t i = 0; i < names.size(); ++i) {
    EXPECT_EQ(r.bodies[i].name, names[i]);
    EXPECT_EQ(r.bodies[i].type, "Rigid Body");
    ASSERT_EQ(r.bodies[i].t_s.size(), 5u);
    EXPECT_EQ(r.bodies[i].NumValid(), 5);
  }
  EXPECT_EQ(r.bodies[0].id, "5B69B3C9AAA411F1153055B909BCCE9F");
  EXPECT_DOUBLE_EQ(r.bodies[0].t_s[4], 0.02);
  // Position columns 5-7 of the first body (after its quaternion): mm, Y-up → world (x, -z, y) m.
  const Eigen::Vector3d p = r.bodies[0].position_in_world[0];
  EXPECT_NEAR(p.x(), -0.984723999, 1e-12);
  EXPECT_NEAR(p.y(), -1.558305908, 1e-12);
  EXPECT_NEAR(p.z(), -0.342050415, 1e-12);
  // The last body's last frame (columns 41-43 of the row).
  const Eigen::Vector3d q = r.bodies[5].position_in_world[4];
  EXPECT_NEAR(q.x(), -0.985583740, 1e-12);
  EXPECT_NEAR(q.y(), -0.081988998, 1e-12);
  EXPECT_NEAR(q.z(), -0.108398605, 1e-12);
}

TEST(MotiveCsv, ReadsTheRealMotive2MarkerExportWhenMarkersAreBodies) {
  ReferenceFrameOptions frame;
  const std::string msg = ParseErrorOf([&] {
    ReadReferenceTrajectories(MotiveData("motive2_markers_format1.23.csv"), frame, 30.0);
  });
  EXPECT_THAT(msg, ::testing::HasSubstr("motive2_markers_format1.23.csv:3: no rigid body"));
  frame.marker_bodies = true;
  const ReferenceTrajectories r = ReadReferenceTrajectories(MotiveData("motive2_markers_format1.23.csv"), frame, 30.0);
  EXPECT_EQ(r.header.at("Format Version"), "1.23");
  EXPECT_DOUBLE_EQ(r.rate_hz, 360.0);
  // 18 marker triplets; the last three have only empty cells in these frames and are left out.
  ASSERT_EQ(r.bodies.size(), 15u);
  EXPECT_EQ(r.bodies[0].name, "Unlabeled 1036");
  EXPECT_EQ(r.bodies[0].type, "Marker");
  EXPECT_EQ(r.bodies[0].id, "1A2A8F984BAAD11EE");
  EXPECT_EQ(r.bodies[14].name, "Unlabeled 1050");
  ASSERT_EQ(r.bodies[14].t_s.size(), 4u);
  EXPECT_DOUBLE_EQ(r.bodies[14].t_s[3], 0.008);
  EXPECT_NEAR(r.bodies[14].position_in_world[3].x(), 0.432187042, 1e-12);
  EXPECT_NEAR(r.bodies[14].position_in_world[3].y(), -1.562859619, 1e-12);
  EXPECT_NEAR(r.bodies[14].position_in_world[3].z(), 1.434489258, 1e-12);
}

TEST(MotiveCsv, EmptyCellsAreDropoutsAndUnitsAndAxesApply) {
  std::istringstream in(SmallMotive());
  const ReferenceTrajectories r = ReadMotiveCsv(in, "small.csv", ReferenceFrameOptions());
  ASSERT_EQ(r.bodies.size(), 2u);
  EXPECT_EQ(r.bodies[1].name, "bowl");
  EXPECT_EQ(r.bodies[1].NumValid(), 2);
  EXPECT_FALSE(r.bodies[1].position_in_world[1].allFinite());
  EXPECT_TRUE(r.bodies[0].position_in_world[1].isApprox(Eigen::Vector3d(1.001, -0.003, 2.0)));
  ReferenceFrameOptions shifted;
  shifted.world_axes = {"x", "y", "z"};
  shifted.origin_in_world_m = {1.0, 0.0, -1.0};
  std::istringstream in_m(SmallMotive("Meters"));
  const ReferenceTrajectories m = ReadMotiveCsv(in_m, "m.csv", shifted);
  EXPECT_TRUE(m.bodies[0].position_in_world[0].isApprox(Eigen::Vector3d(1001.0, 2000.0, 2999.0)));
}

TEST(MotiveCsv, MalformedFilesNameFileLineAndColumn) {
  const ReferenceFrameOptions frame;
  auto read = [&](const std::string& text) {
    return ParseErrorOf([&] {
      std::istringstream in(text);
      ReadMotiveCsv(in, "bad.csv", frame);
    });
  };
  EXPECT_EQ(read(SmallMotive("Furlongs")),
            "bad.csv:1: column 18: unknown Length Units 'Furlongs' (expected Meters, Centimeters or Millimeters)");
  EXPECT_EQ(read(SmallMotive("Millimeters", "abc")),
            "bad.csv:9: column 9: cup Z: expected a number or an empty cell, got 'abc'");
  std::string no_units = SmallMotive();
  no_units.replace(no_units.find(",Length Units,Millimeters"), 25, "");
  EXPECT_EQ(read(no_units), "bad.csv:1: column 19: missing 'Length Units' in the Motive header line");
  // The first line missing entirely.
  const std::string body = SmallMotive();
  EXPECT_EQ(read(body.substr(body.find('\n') + 1)),
            "bad.csv:2: column 1: expected a Motive header line starting 'Format Version'");
  // The Name row missing.
  std::string no_name = SmallMotive();
  const size_t name_at = no_name.find(",Name,");
  no_name.erase(name_at, no_name.find('\n', name_at) - name_at + 1);
  EXPECT_EQ(read(no_name), "bad.csv:6: column 1: missing the 'Name' header row before 'Frame'");
  // A rigid body without a single frame.
  std::string empty_bowl = SmallMotive();
  for (const char* row : {"0,0,0,1,10,20,30\n", "0,0,0,1,12,20,30\n"})
    empty_bowl.replace(empty_bowl.find(row), std::string(row).size(), ",,,,,,\n");
  EXPECT_EQ(read(empty_bowl), "bad.csv:4: column 14: Rigid Body 'bowl' has no frames (every cell is empty)");
  // No data rows; time going backwards.
  EXPECT_EQ(read(body.substr(0, body.find("0,0.000000"))), "bad.csv:7: column 1: no frames after the header");
  std::string backwards = SmallMotive();
  backwards.replace(backwards.find("2,0.016667"), 10, "2,0.001000");
  EXPECT_EQ(read(backwards), "bad.csv:10: column 2: Time 0.001 does not increase (previous 0.008333)");
}

TEST(MotiveCsv, WriterRoundTripsThroughTheReader) {
  MotiveTake take;
  take.rate_hz = 120.0;
  ReferenceBody body{"cereal", "Rigid Body", "7", {0.0, 1.0 / 120, 2.0 / 120},
                     {Eigen::Vector3d(0.1, -0.2, 0.83), Eigen::Vector3d::Constant(NAN), Eigen::Vector3d(0.1, -0.25, 0.9)}};
  take.bodies = {body};
  std::ostringstream out;
  WriteMotiveCsv(out, take, ReferenceFrameOptions());
  std::istringstream in(out.str());
  const ReferenceTrajectories r = ReadMotiveCsv(in, "w.csv", ReferenceFrameOptions());
  ASSERT_EQ(r.bodies.size(), 1u);
  EXPECT_EQ(r.bodies[0].name, "cereal");
  EXPECT_EQ(r.bodies[0].id, "7");
  EXPECT_DOUBLE_EQ(r.rate_hz, 120.0);
  EXPECT_FALSE(r.bodies[0].position_in_world[1].allFinite());
  EXPECT_LT((r.bodies[0].position_in_world[2] - body.position_in_world[2]).norm(), 1e-8);
  EXPECT_NEAR(r.bodies[0].t_s[2], 2.0 / 120, 1e-6);
}

TEST(PlainReferenceCsv, ObjectsTimesAndDropouts) {
  std::istringstream in("object,time_s,x,y,z\ncup,0.0,1,2,3\nbowl,0.0,4,5,6\ncup,0.1,,,\ncup,0.2,1.5,2,3\n");
  const ReferenceTrajectories r = ReadPlainReferenceCsv(in, "p.csv", 30.0);
  ASSERT_EQ(r.bodies.size(), 2u);
  EXPECT_EQ(r.bodies[0].t_s.size(), 3u);
  EXPECT_EQ(r.bodies[0].NumValid(), 2);
  std::istringstream frames("frame,x_m,y_m,z_m\n0,1,2,3\n3,1,2,4\n");
  const ReferenceTrajectories f = ReadPlainReferenceCsv(frames, "f.csv", 30.0);
  EXPECT_DOUBLE_EQ(f.bodies[0].t_s[1], 0.1);
  std::istringstream bad("object,time_s,x,y,z\ncup,0.0,1,two,3\n");
  EXPECT_EQ(ParseErrorOf([&] { ReadPlainReferenceCsv(bad, "b.csv", 30.0); }),
            "b.csv:2: column 4: y: expected a number, got 'two'");
  std::istringstream no_header("a,b,c\n1,2,3\n");
  EXPECT_THAT(ParseErrorOf([&] { ReadPlainReferenceCsv(no_header, "h.csv", 30.0); }),
              ::testing::StartsWith("h.csv:1: column 1: expected a header naming time_s"));
}

TEST(ReferenceFrameOptions, RejectsMirrorsAndUnknownAxes) {
  ReferenceFrameOptions o;
  EXPECT_NO_THROW(o.Check());
  EXPECT_TRUE(o.WorldFromReferenceRotation().isApprox((Eigen::Matrix3d() << 1, 0, 0, 0, 0, -1, 0, 1, 0).finished()));
  o.world_axes = {"x", "z", "y"};
  EXPECT_THROW(o.Check(), OptionError);
  o.world_axes = {"x", "x", "y"};
  EXPECT_THROW(o.Check(), OptionError);
  o.world_axes = {"x", "w", "y"};
  EXPECT_THROW(o.Check(), OptionError);
}

}  // namespace
}  // namespace mvtrack
