<?xml version="1.0"?>
<opencv_storage>
<cameras>
  <_>
    <camera_name>cam1</camera_name>
    <camera_matrix type_id="opencv-matrix">
      <rows>3</rows>
      <cols>3</cols>
      <dt>d</dt>
      <data>
        1.0953140298556345e+03 0. 9.7856368229797147e+02 0.
        1.0958126438824906e+03 5.6417785896399039e+02 0. 0. 1.</data></camera_matrix>
    <distortion_coefficients type_id="opencv-matrix">
      <rows>5</rows>
      <cols>1</cols>
      <dt>d</dt>
      <data>
        0. 0. 0. 0. 0.</data></distortion_coefficients>
    <rvec type_id="opencv-matrix">
      <rows>3</rows>
      <cols>1</cols>
      <dt>d</dt>
      <data>
        1.3397421422655469e+00 -1.8150172663138244e+00
        1.1210540966695524e+00</data></rvec>
    <tvec type_id="opencv-matrix">
      <rows>3</rows>
      <cols>1</cols>
      <dt>d</dt>
      <data>
        2.9204416473990475e+00 1.6535217385140486e+00
        1.6260791263256307e+00</data></tvec></_>
  <_>
    <camera_name>cam2</camera_name>
    <camera_matrix type_id="opencv-matrix">
      <rows>3</rows>
      <cols>3</cols>
      <dt>d</dt>
      <data>
        1.0504873264793780e+03 0. 9.7293927829317727e+02 0.
        1.0530945953835285e+03 5.4043294577784980e+02 0. 0. 1.</data></camera_matrix>
    <distortion_coefficients type_id="opencv-matrix">
      <rows>5</rows>
      <cols>1</cols>
      <dt>d</dt>
      <data>
        0. 0. 0. 0. 0.</data></distortion_coefficients>
    <rvec type_id="opencv-matrix">
      <rows>3</rows>
      <cols>1</cols>
      <dt>d</dt>
      <data>
        9.8225832151208770e-01 2.1495458175763709e+00
        -1.3329379965869546e+00</data></rvec>
    <tvec type_id="opencv-matrix">
      <rows>3</rows>
      <cols>1</cols>
      <dt>d</dt>
      <data>
        2.2078584142986042e+00 -1.5225137986748243e+00
        7.7557171127895108e+00</data></tvec></_>
  <_>
    <camera_name>cam3</camera_name>
    <camera_matrix type_id="opencv-matrix">
      <rows>3</rows>
      <cols>3</cols>
      <dt>d</dt>
      <data>
        1.0862182452500206e+03 0. 9.7417869738004401e+02 0.
        1.0874957947480052e+03 5.4720948345495742e+02 0. 0. 1.</data></camera_matrix>
    <distortion_coefficients type_id="opencv-matrix">
      <rows>5</rows>
      <cols>1</cols>
      <dt>d</dt>
      <data>
        0. 0. 0. 0. 0.</data></distortion_coefficients>
    <rvec type_id="opencv-matrix">
      <rows>3</rows>
      <cols>1</cols>
      <dt>d</dt>
      <data>
        1.7510383041629092e+00 1.2460588971972948e+00
        -7.6382588729911516e-01</data></rvec>
    <tvec type_id="opencv-matrix">
      <rows>3</rows>
      <cols>1</cols>
      <dt>d</dt>
      <data>
        -2.7958850064677314e+00 -1.3296257856669000e+00
        7.2812040665051310e+00</data></tvec></_>
  <_>
    <camera_name>cam4</camera_name>
    <camera_matrix type_id="opencv-matrix">
      <rows>3</rows>
      <cols>3</cols>
      <dt>d</dt>
      <data>
        1.0657678295219453e+03 0. 9.7987224604893800e+02 0.
        1.0669585920475977e+03 5.5726984671994353e+02 0. 0. 1.</data></camera_matrix>
    <distortion_coefficients type_id="opencv-matrix">
      <rows>5</rows>
      <cols>1</cols>
      <dt>d</dt>
      <data>
        0. 0. 0. 0. 0.</data></distortion_coefficients>
    <rvec type_id="opencv-matrix">
      <rows>3</rows>
      <cols>1</cols>
      <dt>d</dt>
      <data>
        1.7339683860525796e+00 -1.3888495881590295e+00
        8.5321651711549118e-01</data></rvec>
    <tvec type_id="opencv-matrix">
      <rows>3</rows>
      <cols>1</cols>
      <dt>d</dt>
      <data>
        1.0902006212151278e+00 2.1426262594048104e+00
        6.7267893129614986e-01</data></tvec></_></cameras>
</opencv_storage>
