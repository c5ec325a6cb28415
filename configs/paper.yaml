# mvtrack rig configuration preset: the paper's own tracking configuration (Tracking tableware
# in 3D from multiple webcams, §4.4-4.5), to measure what mvtrack's components add on the same
# detections and cameras (`mvtrack track --paper-mode`, `mvtrack demo` compare with it). It
# changes the tracking section only; applied over a rig's config, every other option is the
# rig's. Select it for a rig config of your own with `preset: [tsd, paper]`.
# Units: metres, radians, pixels, seconds.
preset: tsd
tracking:
  input:
    duplicate_box_iou: 1.0          # the paper kept every box its detector gave
  measurement:
    lens_distortion: false          # its rays and EKF ignored the lens distortion
    box_sigma_fraction: 0.0         # its noise: sigma (2 - conf)^10, no box-size part
    confidence_widens_gate: true
    robust_dof: 0.0                 # a Gaussian update
    estimate_noise: false
    single_camera_depth: free       # one camera's update moves a track along its ray too
    box_height_log_sigma: 0.0
    box_from_floor: false
    cut_box_probability: 0.0
  motion:
    model: random_walk              # position-only random walk, +0.1 I m² per frame at 30 fps
    random_walk_variance_m2_per_s: 3.0
  association:
    mode: nearest_ray               # each detection to the track nearest its ray, within 10 cm
    nearest_ray_distance_m: 0.1
  hypotheses: {count: 1}
  duplicates: {enabled: false}
  ending:
    rules: [missed]                 # a track ends only when no camera sees it
    min_measured_cameras: 1         # every measured frame counts towards min_measured_s
  volume: {enabled: false}
  linking: {enabled: false}
  smoothing: {enabled: false}
