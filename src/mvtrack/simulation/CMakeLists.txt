# Simulated trials with ground truth (issue 4): scene, motion, synthetic detector, writer.
mvtrack_add_library(NAME mvtrack_simulation
  SRCS
    detection_model.cc
    motion.cc
    pov_camera.cc
    scene.cc
    simulated_clicks.cc
    mocap_reference.cc
    simulation_options.cc
    simulator.cc
    trial_writer.cc
    video_renderer.cc
  PUBLIC_LINK mvtrack_io mvtrack_image mvtrack_camera
  PRIVATE_LINK mvtrack_util ${OpenCV_LIBS})

mvtrack_add_test(NAME simulation_test
  SRCS simulation_test.cc
  LINK mvtrack_simulation)

mvtrack_add_test(NAME video_renderer_test
  SRCS video_renderer_test.cc
  LINK mvtrack_simulation ${OpenCV_LIBS})
