#pragma once
// Options of the simulated point-of-view camera (section `simulation.pov`); what they drive is
// pov_camera.h.

namespace mvtrack {

// Section `simulation.pov`.
struct PovSimulationOptions {
  double eye_below_top_m = 0.12;
  double head_lag_s = 0.25;
  double gaze_pitch_share = 0.7;
  double sway_deg = 3.0;
  double bob_m = 0.01;
  double mount_error_m = 0.05;
  double mount_error_deg = 10.0;
  double drift_m = 0.02;
  double drift_deg = 2.0;
  double mocap_position_noise_m = 0.0003;
  double mocap_rotation_noise_deg = 0.1;
  double dropout_share = 0.02;
  double mean_dropout_s = 0.1;
  int clicked_frames = 4;

  template <typename V>
  void VisitFields(V& v) {
    v("eye_below_top_m", eye_below_top_m, "head body origin below the top of the person [m]");
    v("head_lag_s", head_lag_s, "time constant of the head turning towards where the hands work [s]");
    v("gaze_pitch_share", gaze_pitch_share, "share of the gaze's pitch the head takes (the eyes do the rest)");
    v("sway_deg", sway_deg, "amplitude of the slow random head motion [deg]");
    v("bob_m", bob_m, "vertical head bob while walking [m]");
    v("mount_error_m", mount_error_m, "true mount's centre this far from the config's nominal one [m]");
    v("mount_error_deg", mount_error_deg, "true mount's rotation this far from the nominal one [deg]");
    v("drift_m", drift_m, "the mount's drift over the trial, translation [m]");
    v("drift_deg", drift_deg, "the mount's drift over the trial, rotation [deg]");
    v("mocap_position_noise_m", mocap_position_noise_m, "normal noise of each head position coordinate [m]");
    v("mocap_rotation_noise_deg", mocap_rotation_noise_deg, "normal noise of the head rotation about each axis [deg]");
    v("dropout_share", dropout_share, "long-run share of head samples lost (in runs)");
    v("mean_dropout_s", mean_dropout_s, "mean length of a head dropout run [s]");
    v("clicked_frames", clicked_frames,
      "video frames with simulated landmark clicks (imageannotations.yaml), spread over the trial; 0: none [frames]");
  }
  void Check() const;
};

}  // namespace mvtrack
