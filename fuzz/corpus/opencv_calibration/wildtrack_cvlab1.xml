<?xml version="1.0"?>
<opencv_storage>
<camera_name>"CVLab 1"</camera_name>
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
  <rvec>
    1.759099006652832 0.46710100769996643 -0.331699013710022
   </rvec> 
  <tvec>
    -525.8941650390625 45.40763473510742 986.7235107421875
  </tvec>
</opencv_storage>
