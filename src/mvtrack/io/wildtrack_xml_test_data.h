#pragma once
// Test data: WILDTRACK's calibration XML as the dataset ships it (OpenCV FileStorage; data over
// several lines, rvec and tvec as plain number lists without type_id), for the io tests.

namespace mvtrack::test {

// CVLab1's intrinsics (a plain camera matrix) and extrinsics (rvec; tvec in cm).
inline constexpr const char* kWildtrackIntrinsicsXml = R"(<?xml version="1.0"?>
<opencv_storage>
<camera_matrix type_id="opencv-matrix">
  <rows>3</rows>
  <cols>3</cols>
  <dt>d</dt>
  <data>1743.4478759765625 0.0 934.5202026367188 0.0 1735.1566162109375 444.3987731933594 0.0 0.0 1.0</data></camera_matrix>
<distortion_coefficients type_id="opencv-matrix">
  <rows>5</rows>
  <cols>1</cols>
  <dt>d</dt>
  <data>
    0 0
    0 0
    0</data></distortion_coefficients>
</opencv_storage>
)";
inline constexpr const char* kWildtrackExtrinsicsXml = R"(<?xml version="1.0"?>
<opencv_storage>
  <rvec>
    1.759099006652832 0.46710100769996643 -0.331699013710022
   </rvec>
  <tvec>
    -525.8941650390625 45.40763473510742 986.7235107421875
  </tvec>
</opencv_storage>
)";

}  // namespace mvtrack::test
