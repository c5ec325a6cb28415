// The importers of public datasets (CMC, WILDTRACK, OpenCV calibration pairs) on small files
// written here in the datasets' own layouts, with cameras whose projections are known.

#include <fstream>
#include <sstream>

#include <unistd.h>

#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>

#include "mvtrack/camera/camera.h"
#include "mvtrack/camera/pose_conversions.h"
#include "mvtrack/io/cmc_import.h"
#include "mvtrack/io/trial.h"
#include "mvtrack/io/wildtrack_import.h"
#include "mvtrack/io/wildtrack_xml_test_data.h"
#include "mvtrack/util/error.h"

namespace mvtrack {
namespace {

namespace fs = std::filesystem;

fs::path FreshDir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("mvtrack_dataset_import_" + name + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

void WriteText(const fs::path& path, const std::string& text) {
  fs::create_directories(path.parent_path());
  std::ofstream(path) << text;
}

TEST(OpenCvCalibrationPair, WildtrackXmlInCentimetresProjectsLikeOpenCv) {
  const ImportedCamera c =
      ReadOpenCvCalibrationPair(test::kWildtrackIntrinsicsXml, "intr_CVLab1.xml", test::kWildtrackExtrinsicsXml, "extr_CVLab1.xml", "CVLab1", 0.01);
  EXPECT_EQ(c.name, "CVLab1");
  EXPECT_FALSE(c.image_size_known);
  EXPECT_DOUBLE_EQ(c.intrinsics.fx, 1743.4478759765625);
  // A point on the ground (metres) projects where cv::projectPoints puts it in centimetres.
  const cv::Mat k = (cv::Mat_<double>(3, 3) << 1743.4478759765625, 0, 934.5202026367188, 0, 1735.1566162109375,
                     444.3987731933594, 0, 0, 1);
  const cv::Mat rvec = (cv::Mat_<double>(3, 1) << 1.759099006652832, 0.46710100769996643, -0.331699013710022);
  const cv::Mat tvec = (cv::Mat_<double>(3, 1) << -525.8941650390625, 45.40763473510742, 986.7235107421875);
  const Camera camera(c.name, c.intrinsics, c.world_from_cam);
  for (const Eigen::Vector3d& x_m : {Eigen::Vector3d(1.0, 2.0, 0.0), Eigen::Vector3d(-1.5, 6.0, 1.7)}) {
    std::vector<cv::Point2d> expected;
    cv::projectPoints(std::vector<cv::Point3d>{{100 * x_m.x(), 100 * x_m.y(), 100 * x_m.z()}}, rvec, tvec, k,
                      cv::Mat::zeros(5, 1, CV_64F), expected);
    const auto pixel = camera.ProjectWorld(x_m);
    ASSERT_TRUE(pixel.has_value());
    EXPECT_NEAR(pixel->x(), expected[0].x, 1e-6);
    EXPECT_NEAR(pixel->y(), expected[0].y, 1e-6);
  }
}

TEST(OpenCvCalibrationPair, FolderPairsByNameAndNamesWhatIsMissing) {
  const fs::path dir = FreshDir("pairs");
  WriteText(dir / "intrinsic_zero/intr_B.xml", test::kWildtrackIntrinsicsXml);
  WriteText(dir / "intrinsic_zero/intr_A.xml", test::kWildtrackIntrinsicsXml);
  WriteText(dir / "intrinsic_original/intr_A.xml", test::kWildtrackIntrinsicsXml);
  WriteText(dir / "extrinsic/extr_A.xml", test::kWildtrackExtrinsicsXml);
  WriteText(dir / "extrinsic/extr_B.xml", test::kWildtrackExtrinsicsXml);
  CalibrationReadOptions options;
  options.metres_per_unit = 0.01;
  // intr_A twice (zero and original): the folder must be chosen.
  EXPECT_THROW(ReadOpenCvCalibrationPairs(dir, options), FileError);
  options.intrinsics_folder = "intrinsic_zero";
  const std::vector<ImportedCamera> cameras = ReadOpenCvCalibrationPairs(dir, options);
  ASSERT_EQ(cameras.size(), 2u);
  EXPECT_EQ(cameras[0].name, "A");
  EXPECT_EQ(cameras[1].name, "B");
  EXPECT_EQ(GuessCalibrationFormat(dir), CalibrationFormat::kOpenCvPairs);
  WriteText(dir / "extrinsic/extr_C.xml", test::kWildtrackExtrinsicsXml);
  try {
    ReadOpenCvCalibrationPairs(dir, options);
    ADD_FAILURE() << "no error";
  } catch (const FileError& e) {
    EXPECT_NE(std::string(e.what()).find("extr_C.xml: camera 'C' has no intrinsics file"), std::string::npos)
        << e.what();
  }
  fs::remove(dir / "extrinsic/extr_C.xml");
  WriteText(dir / "extrinsic/extr_B.xml", "<?xml version=\"1.0\"?>\n<opencv_storage>\n<rvec>1 2</rvec>\n"
                                          "<tvec>1 2 3</tvec>\n</opencv_storage>\n");
  try {
    ReadOpenCvCalibrationPairs(dir, options);
    ADD_FAILURE() << "no error";
  } catch (const ParseError& e) {
    EXPECT_NE(std::string(e.what()).find("extr_B.xml:3: rvec: expected a vector of 3 numbers"), std::string::npos)
        << e.what();
  }
  fs::remove_all(dir);
}

// Two CMC-like cameras 4 m apart at 2.2 m, looking across a room; P = K [R | t].
struct CmcFixture {
  fs::path dir;
  std::vector<ImportedCamera> cameras;
  CmcImportOptions options;
};

CmcFixture WriteCmcLikeDataset(const std::string& name) {
  CmcFixture f;
  f.dir = FreshDir(name);
  Intrinsics k;
  k.fx = k.fy = 1200;
  k.cx = 960;
  k.cy = 512;
  k.width_px = 1920;
  k.height_px = 1024;
  f.cameras = {{"cam1", k, true, WorldFromCamFromTsd({0.2, 0.2, 2.2, 1.13, -0.3, 0.0})},
               {"cam2", k, true, WorldFromCamFromTsd({7.5, 0.2, 2.2, -1.13, -0.3, 0.0})}};
  std::ostringstream p_text;
  WriteProjectionMatrices(p_text, f.cameras, 1.0);
  WriteText(f.dir / "P.txt", p_text.str());
  // Frame 1: a person (0.9), a chair (class 62), a weak person (0.2); frame 3 only in Cam_1.
  WriteText(f.dir / "CMC1/Cam_1/000001.csv",
            "1.0,1.0,0.25,0.5,0.75,0.625,0.9\n1.0,62.0,0.1,0.1,0.2,0.2,0.95\n1.0,1.0,0.5,0.5,0.6,0.6,0.2\n");
  WriteText(f.dir / "CMC1/Cam_1/000003.csv", "3.0,1.0,0.0,0.0,1.0,1.0,0.5\n");
  WriteText(f.dir / "CMC1/Cam_2/000001.csv", "");
  WriteText(f.dir / "CMC1/Cam_2/notes.txt", "not a detection file");
  WriteText(f.dir / "GT.txt",
            "1 1 -1 -1 -1 -1 -1 4.0 2.0 0.9 0.5 0.5 0.9\n"
            "2 1 -1 -1 -1 -1 -1 4.1 2.0 0.9 0.5 0.5 0.9\n"
            "4 2 -1 -1 -1 -1 -1 4.0 -5.0 0.9 0.5 0.5 0.9\n");
  f.options.detections_dir = f.dir / "CMC1";
  f.options.projection_matrices = f.dir / "P.txt";
  f.options.truth = f.dir / "GT.txt";
  f.options.name = "cmc1";
  return f;
}

TEST(CmcImport, DetectionsInPixelsPosesTruthAndRig) {
  const CmcFixture f = WriteCmcLikeDataset("cmc");
  const ImportedTrial trial = ImportCmcTrial(f.options);
  ASSERT_EQ(trial.cameras.size(), 2u);
  for (size_t i = 0; i < 2; ++i) {
    EXPECT_NEAR((trial.cameras[i].world_from_cam.translation - f.cameras[i].world_from_cam.translation).norm(), 0,
                1e-9);
    EXPECT_NEAR(trial.cameras[i].intrinsics.fx, 1200, 1e-6);
    EXPECT_EQ(trial.cameras[i].intrinsics.height_px, 1024);
  }
  ASSERT_EQ(trial.detections.size(), 2u);
  const CameraDetections& cam1 = trial.detections.at("cam1");
  EXPECT_EQ(cam1.class_names, std::vector<std::string>{"person"});
  ASSERT_EQ(cam1.frames.size(), 4u);  // the truth reaches frame 4
  ASSERT_EQ(cam1.frames[0].size(), 1u);  // the chair and the 0.2 score are dropped
  const Detection& d = cam1.frames[0][0];
  EXPECT_DOUBLE_EQ(d.x_centre_px, 0.5625 * 1920);
  EXPECT_DOUBLE_EQ(d.y_centre_px, 0.5 * 1024);
  EXPECT_DOUBLE_EQ(d.width_px, 0.125 * 1920);
  EXPECT_DOUBLE_EQ(d.height_px, 0.5 * 1024);
  EXPECT_DOUBLE_EQ(d.confidence, 0.9);
  EXPECT_TRUE(cam1.frames[1].empty());
  EXPECT_EQ(cam1.frames[2].size(), 1u);
  EXPECT_TRUE(trial.detections.at("cam2").frames[0].empty());
  ASSERT_EQ(trial.truth.size(), 3u);
  EXPECT_EQ(trial.truth[0].frame, 0);
  EXPECT_EQ(trial.truth[0].class_name, "person");
  EXPECT_EQ(trial.truth[0].num_cameras, 2);  // the room centre: both see it
  EXPECT_EQ(trial.truth[2].num_cameras, 0);  // behind both cameras, outside their views
  EXPECT_EQ(trial.rig.presets, std::vector<std::string>{"people"});
  EXPECT_DOUBLE_EQ(trial.rig.scene.fps, 4.0);
  ASSERT_NE(trial.rig.scene.FindLandmarkGroup("measurement-area"), nullptr);
  EXPECT_DOUBLE_EQ(trial.rig.scene.FindLandmarkGroup("measurement-area")->points[1].position_in_world.x(), 6.3);

  // Written as a trial folder that the track/evaluate stages find.
  const fs::path out = f.dir / "trial";
  WriteImportedTrial(out, "s001t01", trial);
  const TrialFiles files = DiscoverTrial(out);
  EXPECT_EQ(files.detections.size(), 2u);
  EXPECT_TRUE(files.camera_poses.has_value());
  EXPECT_TRUE(files.ground_truth.has_value());
  const RigConfig rig = ReadRigConfig(out / kImportedRigFileName);
  EXPECT_EQ(rig.presets, std::vector<std::string>{"people"});
  EXPECT_EQ(rig.scene.cameras.size(), 2u);
  EXPECT_EQ(rig.scene.name, "cmc1");
  EXPECT_TRUE(rig.sections.count("tracking"));  // from the preset
  EXPECT_EQ(ReadTsdDetections(files.detections.at("cam1")).frames[0].size(), 1u);
  EXPECT_THROW(WriteImportedTrial(out, "trial1", trial), OptionError);
  fs::remove_all(f.dir);
}

TEST(CmcImport, BrokenFilesNameFileAndLine) {
  const CmcFixture f = WriteCmcLikeDataset("cmc_bad");
  const std::pair<const char*, const char*> cases[] = {
      {"1.0,1.0,0.25,0.5,0.75,0.625\n", "expected 7 fields"},
      {"1.0,1.0,0.25,0.5,1.75,0.625,0.9\n", "column 5 (ymax): expected a coordinate normalised to [0, 1]"},
      {"2.0,1.0,0.25,0.5,0.75,0.625,0.9\n", "column 1 (frame): expected 1 (the file's number), got 2"},
      {"1.0,1.0,0.75,0.5,0.25,0.625,0.9\n", "expected ymin <= ymax"},
      {"1.0,person,0.25,0.5,0.75,0.625,0.9\n", "column 2 (coco_class): expected a number"},
      {"1.0,1.0,0.25,0.5,0.75,0.625,1.9\n", "column 7 (score)"},
  };
  for (const auto& [row, fragment] : cases) {
    WriteText(f.dir / "CMC1/Cam_2/000001.csv", std::string("1.0,1.0,0.1,0.1,0.2,0.2,0.9\n") + row);
    try {
      ImportCmcTrial(f.options);
      ADD_FAILURE() << "no error for " << row;
    } catch (const ParseError& e) {
      EXPECT_NE(std::string(e.what()).find("Cam_2/000001.csv:2:"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    }
  }
  WriteText(f.dir / "CMC1/Cam_2/000001.csv", "");
  WriteText(f.dir / "CMC1/Cam_3/000001.csv", "");
  try {
    ImportCmcTrial(f.options);
    ADD_FAILURE() << "no error for a camera folder the projection matrices lack";
  } catch (const DataError& e) {
    EXPECT_NE(std::string(e.what()).find("camera 'cam3'"), std::string::npos) << e.what();
  }
  fs::remove_all(f.dir);
}

const char* kAnnotationFrame0 = R"([
    {"personID": 7, "positionID": 456826,
     "views": [{"viewNum": 0, "xmax": 1561, "xmin": 1510, "ymax": 299, "ymin": 139},
               {"viewNum": 1, "xmax": -1, "xmin": -1, "ymax": -1, "ymin": -1}]},
    {"personID": 9, "positionID": 481,
     "views": [{"viewNum": 1, "xmax": 110, "xmin": 100, "ymax": 400, "ymin": 200}]}
])";

TEST(WildtrackImport, BoxesAsDetectionsGroundTruthFromPositionId) {
  const fs::path dir = FreshDir("wildtrack");
  for (const char* cam : {"CVLab1", "CVLab2"}) {
    WriteText(dir / "calibrations/intrinsic_zero" / (std::string("intr_") + cam + ".xml"), test::kWildtrackIntrinsicsXml);
    WriteText(dir / "calibrations/intrinsic_original" / (std::string("intr_") + cam + ".xml"), test::kWildtrackIntrinsicsXml);
    WriteText(dir / "calibrations/extrinsic" / (std::string("extr_") + cam + ".xml"), test::kWildtrackExtrinsicsXml);
  }
  WriteText(dir / "annotations_positions/00000000.json", kAnnotationFrame0);
  WriteText(dir / "annotations_positions/00000010.json", "[]");
  WildtrackImportOptions options;
  options.annotations_dir = dir / "annotations_positions";
  options.calibrations_dir = dir / "calibrations";
  const ImportedTrial trial = ImportWildtrackTrial(options);
  ASSERT_EQ(trial.cameras.size(), 2u);
  EXPECT_EQ(trial.cameras[0].intrinsics.width_px, 1920);
  EXPECT_DOUBLE_EQ(trial.rig.scene.fps, 2.0);
  const CameraDetections& c1 = trial.detections.at("CVLab1");
  ASSERT_EQ(c1.frames.size(), 3u);  // files 0 and 10 at a step of 5: frames 0..2
  ASSERT_EQ(c1.frames[0].size(), 1u);
  EXPECT_DOUBLE_EQ(c1.frames[0][0].x_centre_px, 1535.5);
  EXPECT_DOUBLE_EQ(c1.frames[0][0].height_px, 160.0);
  EXPECT_DOUBLE_EQ(c1.frames[0][0].confidence, 1.0);
  EXPECT_EQ(trial.detections.at("CVLab2").frames[0].size(), 1u);  // -1 box skipped
  ASSERT_EQ(trial.truth.size(), 2u);
  EXPECT_EQ(trial.truth[0].object_id, 7);
  // 456826 = 951 * 480 + 346: X = -3 + 0.025 * 346, Y = -9 + 0.025 * 951.
  EXPECT_NEAR(trial.truth[0].position_in_world.x(), 5.65, 1e-12);
  EXPECT_NEAR(trial.truth[0].position_in_world.y(), 14.775, 1e-12);
  EXPECT_EQ(trial.truth[0].position_in_world.z(), 0.0);
  EXPECT_EQ(trial.truth[0].num_cameras, 1);
  EXPECT_NEAR(trial.truth[1].position_in_world.x(), -2.975, 1e-12);
  EXPECT_NEAR(trial.truth[1].position_in_world.y(), -8.975, 1e-12);
  // What the importer knows of the data, as presets named for it, none of it as keys in code.
  EXPECT_EQ(trial.rig.presets, (std::vector<std::string>{"people", "annotated-boxes", "ground-plane"}));
  EXPECT_EQ(trial.rig.sections.count("tracking"), 0u);
  std::stringstream written;
  WriteRigConfig(written, trial.rig);
  const RigConfig back = ReadRigConfig(written, "rig.yaml");
  const YAML::Node tracking = back.sections.at("tracking");
  // Annotated boxes: matched across cameras in 3D, two cameras start a track.
  EXPECT_EQ(tracking["association"]["mode"].as<std::string>(), "multi_view");
  EXPECT_EQ(tracking["initiation"]["multi_class_min_cameras"].as<int>(), 2);
  // Ground-plane truth: the boxes' bottom centres are tracked; the people preset's other keys stay.
  EXPECT_EQ(tracking["measurement"]["point"].as<std::string>(), "bottom");
  EXPECT_EQ(tracking["measurement"]["sigma_px"].as<double>(), 2.0);

  options.max_frames = 1;
  EXPECT_EQ(ImportWildtrackTrial(options).detections.at("CVLab1").frames.size(), 1u);
  options.max_frames = 0;
  WriteText(dir / "annotations_positions/00000010.json",
            "[\n {\"personID\": 3, \"positionID\": 5,\n  \"views\": [{\"viewNum\": 2, \"xmax\": 1, \"xmin\": 0, "
            "\"ymax\": 1, \"ymin\": 0}]}\n]\n");
  try {
    ImportWildtrackTrial(options);
    ADD_FAILURE() << "no error";
  } catch (const ParseError& e) {
    EXPECT_NE(std::string(e.what()).find("00000010.json:3:"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("viewNum: expected a view in [0, 1]"), std::string::npos) << e.what();
  }
  WriteText(dir / "annotations_positions/00000010.json", "[{\"personID\": 3, \"views\": []}]");
  EXPECT_THROW(ImportWildtrackTrial(options), ParseError);
  WriteText(dir / "annotations_positions/00000012.json", "[]");
  EXPECT_THROW(ImportWildtrackTrial(options), FileError);  // 12 is off the 5-frame step
  fs::remove_all(dir);
}

}  // namespace
}  // namespace mvtrack
