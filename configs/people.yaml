# mvtrack rig configuration preset: people walking in a room.
# Select it with `--config people.yaml` (built in: no file needed), or start a rig config of
# your own cameras with `preset: people` (every key you give replaces the preset's).
# The example rig: four 1920x1080 cameras at 2.2 m in the corners of an 8 x 4 m room, looking
# at its centre; replace `cameras:` with yours (`mvtrack convert calibration ... --to config`).
# Units: metres, radians, pixels, seconds.
name: people
fps: 10

intrinsics: {fx: 1400, fy: 1400, cx: 960, cy: 540, k1: 0, k2: 0, p1: 0, p2: 0, k3: 0,
             width_px: 1920, height_px: 1080}

cameras:
  - {name: cam1, initial_pose: {x: 0.2, y: 0.2, z: 2.2, pan: 1.1284221038,  tilt: -0.278000651, roll: 0.0}}
  - {name: cam2, initial_pose: {x: 7.8, y: 0.2, z: 2.2, pan: -1.1284221038, tilt: -0.278000651, roll: 0.0}}
  - {name: cam3, initial_pose: {x: 7.8, y: 3.8, z: 2.2, pan: -2.0131705498, tilt: -0.278000651, roll: 0.0}}
  - {name: cam4, initial_pose: {x: 0.2, y: 3.8, z: 2.2, pan: 2.0131705498,  tilt: -0.278000651, roll: 0.0}}

# The floor of the example room (z = 0), drawn in the plots.
landmarks:
  - name: floor
    movable: false
    points: {ul: [0.0, 0.0, 0.0], ur: [8.0, 0.0, 0.0], lr: [8.0, 4.0, 0.0], ll: [0.0, 4.0, 0.0]}
    outline: [ul, ur, lr, ll]

# COCO's person; several people at once (not unique). size_m: shoulder width, depth, height.
classes:
  - {name: person, unique: false, size_m: [0.5, 0.4, 1.7]}

# Stage options. Absent keys keep their defaults; `mvtrack config show` prints them all.
calibration: {}
detection: {}
# People: walking at up to ~2 m/s; a detector's box centre wanders by a good part of the box
# (tens of pixels at 1080p), not by a fraction of a pixel; two people stand no closer than a
# body width. Chosen on CMC and WILDTRACK (README "Data from elsewhere"); the tracker's own
# people values (durations in seconds, tracking volume) go here too.
tracking:
  min_confidence: 0.3
  # People in a crowd overlap in a view: two boxes of one class overlapping by more than 0.7
  # are two people behind each other as often as a duplicate (a detector's own NMS has chosen
  # already; annotations hold both: WILDTRACK with the preset alone 0.804 / 0.845 keeping them,
  # 0.774 / 0.833 suppressing them). Kept.
  duplicate_box_iou: 1.0
  # The tracked pixel: the box centre (CMC's truth is the body's centroid); `bottom` tracks
  # the box's bottom centre, the feet on the floor, for ground-plane work (WILDTRACK).
  measured_point: centre
  # A detector's box centre wanders in proportion to the box: on CMC's Faster R-CNN boxes its
  # distance from the projected body centre has a median absolute deviation of 0.044 (x) and
  # 0.06 (y) of the box height, about 0.08 sqrt(w h) for a person's box (w ~ 0.36 h).
  sigma_px: 2.0
  box_sigma_fraction: 0.08
  # A real detector's low confidence marks a doubtful box (merged or partial, in a crowd),
  # not a noisier one: it counts less, but is gated on the box's noise above alone.
  confidence_widens_gate: false
  gate_chi2: 20.0
  # Of two people on one camera's ray the nearer has the taller box. A person's box spans
  # from the floor to the top of their head, so each track's box is predicted from its own
  # height (twice its centre's: box_from_floor), and every whole box's height updates the
  # track: it is the depth along the camera's ray that the box's centre cannot tell, and all
  # of CMC's cameras look along the room, where people walk in file. A detector's box height
  # scatters by 5-7 % about a person's (CMC's Faster R-CNN boxes of people alone in view,
  # against the truth's heights); 10 % allows for arms, strides and bending. Boxes off by more
  # than two sigmas (cut by an occluder, merged with a neighbour's) update nothing.
  # CMC2 with 5 % of the boxes dropped, mean of 32 runs: MOTA 0.881 -> 0.943, IDF1 0.566 ->
  # 0.682; WILDTRACK 0.813 / 0.874 -> 0.867 / 0.888. A track of the boxes' bottoms
  # (measured_point: bottom) has no height of its own: there this is off.
  box_height_log_sigma: 0.1
  box_from_floor: true
  # In a crowd a person's box is often cut at the bottom by someone nearer (or the image
  # edge): head and shoulders only, its centre far above the body's. On CMC2 1,085 of 9,095
  # boxes are such partial boxes (their top and centre line fit a person, their bottom does not):
  # about 0.12. A box shorter than a person at the track is also read as cut, scored and
  # measured by its top centre.
  cut_box_probability: 0.12
  # In a crowd one camera's best assignment is often wrong and only later frames tell (who
  # was behind whom): the 32 most likely histories of assignments are kept, ranked by their
  # likelihood (a person hidden behind a nearer one is detected about half the time, one in
  # the open nine times in ten), and the likeliest at the end wins. About 10 x the time
  # (CMC2: 0.4 -> 2.1 s for 65 s of video); 1 decides at once. Copies of one history (all its
  # tracks in nearly the same states: hypothesis_merge_chi2, 0.1) are dropped, which leaves the
  # beam room for the histories that differ (CMC2 IDF1 0.67 -> 0.87).
  hypotheses: 32
  # Two people cannot stand in one place: a history in which two tracks' centres are closer
  # than a body's depth (0.4 m; the centres of people in view at once are closer in 0.5 % of
  # CMC2's pairs, never under 0.25 m) pays up to 20 a frame (a soft hard-core prior), so two
  # tracks drawn together by the boxes two people share where they overlap lose to the history
  # that keeps them apart. CMC2, 32 perturbed runs: IDF1 0.832 -> 0.863 (costs 20 and 50 alike,
  # 5 and 200 less).
  exclusion_distance_m: 0.4
  exclusion_cost: 20.0
  # People never stand quite still: one constant-velocity model, no resting model (which,
  # winning for a few frames, holds a walking person back and hands them to a neighbour).
  rest_model: false
  # Walking is smooth: speed changes by about 0.5 m/s within a second; a person's height
  # much less (0.1 m/s within a second: sitting down takes a few), so a track keeps its
  # person's height through a crossing.
  move_acceleration_noise_m_per_s2: 0.5
  move_vertical_acceleration_noise_m_per_s2: 0.1
  initial_position_sigma_m: 0.2
  initial_velocity_sigma_m_per_s: 1.0
  initial_move_probability: 0.5
  init_ray_distance_m: 0.3
  # Three sigmas of a person's box centre (about 20 px at 1080p).
  init_max_reprojection_px: 60.0
  new_track_min_distance_m: 0.5
  new_track_relaxed_distance_m: 0.5
  # Two tracks closer than this for merge_after_s are one person: two people's centres are
  # never this close for long (shoulder to shoulder they are 0.35 m or more apart).
  merge_distance_m: 0.3
  # One camera alone fixes a far person only poorly (along its ray): a second must confirm
  # the track within a second, in which a walker covers about a metre.
  max_single_camera_s: 1.0
  # The centre of a person's box is about half their height above the floor: held there with
  # this sigma, one camera fixes a person's position (along its ray) and association is not
  # left to the images alone. 0 switches it off.
  height_prior_sigma_m: 0.1
  # A person at the edge of the volume keeps the track until clearly (a body width) outside.
  volume: {end_margin_m: 0.25}
  # No tracklet linking: in a crowd the nearest new track is as often another person's
  # (identities got worse with it on CMC2 and WILDTRACK).
  link: false
simulation: {}
# Multi-view people tracking is scored at 0.5 m (CMC's CLEAR-MOT); WILDTRACK uses 1 m on the
# ground plane (`mvtrack evaluate --ground-plane --threshold 1`).
evaluation:
  match_threshold_m: 0.5
  classes: [person]
plotting: {}
viewer: {}
annotate: {}
