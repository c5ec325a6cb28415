#pragma once
// Calibrations from and to the formats users bring (conventions.md §8): intrinsics and `world_from_cam`
// per camera name.
//
// - OpenCV FileStorage XML/YAML/JSON (cv::FileStorage): `camera_matrix` (3x3),
//   `distortion_coefficients` (4, 5 or 8 values; k4..k6 of the rational model must be 0),
//   `rvec`, `tvec` (3 values each, world→camera: X_cam = R(rvec)·X_world + tvec), optional
//   `image_width`, `image_height`, `camera_name`. One camera at the top level, or several as
//   a `cameras` list of such maps (each with `camera_name`). Without a name, the caller's
//   name list, else the file stem, names a single camera.
// - anipose / Pose2Sim / FreeMoCap TOML: tables `[cam_N]` (N sorted numerically) with `name`,
//   `size` = [width, height], `matrix` (3x3), `distortions` (1 to 5 values k1,k2,p1,p2,k3),
//   `rotation` (Rodrigues of world→camera), `translation` (world→camera), optional
//   `fisheye` (must be false). Other top-level tables (`[metadata]`) are ignored.
// - Projection-matrix text: per camera an optional name line followed by 12 numbers (P row
//   by row, any whitespace), '#' comments; decomposed by DecomposeProjectionMatrix. No
//   distortion, no image size.
//
// - OpenCV pairs (WILDTRACK's layout): per camera an intrinsics file `intr_<name>.xml`
//   (`camera_matrix`, `distortion_coefficients`) and an extrinsics file `extr_<name>.xml`
//   (`rvec`, `tvec`; WILDTRACK writes them as plain number lists, tvec in centimetres), found
//   anywhere under a folder; the camera is named by <name>. Cameras come sorted by name.
//
// Units: the world unit of a file is a setting (`m`, `cm`, `mm`): translations are scaled to
// metres on reading and from metres on writing; rotations and intrinsics are unit-free.

#include <filesystem>
#include <iosfwd>
#include <string>
#include <vector>

#include "mvtrack/camera/models.h"
#include "mvtrack/camera/rigid3.h"
#include "mvtrack/io/camera_poses.h"
#include "mvtrack/io/scene_config.h"

namespace mvtrack {

struct ImportedCamera {
  std::string name;
  Intrinsics intrinsics;
  bool image_size_known = true;  // false: the format has none (projection matrices)
  Rigid3d world_from_cam;        // metres after reading
};

enum class CalibrationFormat { kOpenCv, kToml, kProjectionMatrix, kTsd, kOpenCvPairs };

// "opencv", "toml", "pmatrix", "tsd", "opencv-pairs" (also "anipose", "p", "cameraposes",
// "wildtrack"); OptionError otherwise.
CalibrationFormat ParseCalibrationFormat(const std::string& name);
const char* CalibrationFormatName(CalibrationFormat format);
// From the file name: a folder → opencv-pairs, *.cameraposes.yaml → tsd, .toml → toml, .xml/.yml/.yaml/.json →
// opencv, .txt/.p → pmatrix; OptionError when it cannot tell.
CalibrationFormat GuessCalibrationFormat(const std::filesystem::path& path);

// Metres per file unit for "m", "cm", "mm" (OptionError otherwise).
double MetresPerUnit(const std::string& unit);

struct CalibrationReadOptions {
  double metres_per_unit = 1.0;
  // Names for cameras the file does not name, in file order (OpenCV single camera,
  // projection matrices without name lines). Missing: "cam_<i>" / the file stem.
  std::vector<std::string> camera_names;
  // OpenCV pairs: the subfolder (relative to the input folder) holding the intrinsics files,
  // e.g. WILDTRACK's "intrinsic_zero"; empty: anywhere, and an error when a name has two.
  std::string intrinsics_folder;
};

// Each reader throws ParseError naming the file and the key (TOML: also line and column;
// OpenCV FileStorage and text: line) for a missing key, a matrix of the wrong size, NaN/inf,
// a non-number, a camera matrix that is not upper triangular with positive focal lengths,
// duplicate names.
std::vector<ImportedCamera> ReadOpenCvCalibration(const std::string& text, const std::string& source_name,
                                                  const CalibrationReadOptions& options);
std::vector<ImportedCamera> ReadTomlCalibration(const std::string& text, const std::string& source_name,
                                                const CalibrationReadOptions& options);
// One camera from an intrinsics and an extrinsics FileStorage text (the OpenCV-pairs format).
ImportedCamera ReadOpenCvCalibrationPair(const std::string& intrinsics_text, const std::string& intrinsics_source,
                                         const std::string& extrinsics_text, const std::string& extrinsics_source,
                                         const std::string& name, double metres_per_unit);
// Every `extr_<name>.*` under `folder` with its `intr_<name>.*`. FileError for a folder
// without pairs or an extrinsics file without its intrinsics (naming both paths), ParseError
// as ReadOpenCvCalibration for the files' content.
std::vector<ImportedCamera> ReadOpenCvCalibrationPairs(const std::filesystem::path& folder,
                                                       const CalibrationReadOptions& options);
std::vector<ImportedCamera> ReadProjectionMatrices(std::istream& in, const std::string& source_name,
                                                   const CalibrationReadOptions& options);

// Writers produce files their reader reads back to 1e-12 (17 significant digits).
// OpenCV: a single camera at the top level when there is one, else a `cameras` list; XML
// when `extension` is ".xml", JSON for ".json", YAML otherwise.
std::string FormatOpenCvCalibration(const std::vector<ImportedCamera>& cameras, double metres_per_unit,
                                    const std::string& extension = ".yml");
std::string FormatTomlCalibration(const std::vector<ImportedCamera>& cameras, double metres_per_unit);
// One name line and three rows of P = K [R | t] per camera (distortion cannot be represented).
void WriteProjectionMatrices(std::ostream& out, const std::vector<ImportedCamera>& cameras, double metres_per_unit);

// Reads `path` in `format`. kTsd reads a TSD camera-poses file and takes the intrinsics of
// each camera from `rig` (a camera the rig does not have is a DataError).
std::vector<ImportedCamera> ReadCalibration(const std::filesystem::path& path, CalibrationFormat format,
                                            const CalibrationReadOptions& options, const RigConfig& rig);
// Writes atomically. kTsd writes the TSD camera-poses file (poses only).
void WriteCalibration(const std::filesystem::path& path, CalibrationFormat format,
                      const std::vector<ImportedCamera>& cameras, double metres_per_unit);

// TSD pan/tilt/roll poses of the cameras (conventions.md §5), no landmark offsets.
CameraPoses ToCameraPoses(const std::vector<ImportedCamera>& cameras);
// Cameras of a poses file with the rig's intrinsics; DataError for a camera the rig lacks.
std::vector<ImportedCamera> FromCameraPoses(const CameraPoses& poses, const RigConfig& rig);

// Gives each camera without a known image size the size of the rig's camera of that name.
void FillMissingImageSizes(const RigConfig& rig, std::vector<ImportedCamera>* cameras);

// Sets intrinsics and initial pose of each imported camera in `rig` (adding cameras the rig
// does not have). A camera without a known image size keeps the rig's size (or the default
// for a new camera, with a warning).
void UpdateRigCameras(const std::vector<ImportedCamera>& cameras, RigConfig* rig);

}  // namespace mvtrack
