# mvtrack rig configuration preset: people walking in a room. A preset holds what is true of
# people and person detectors (classes, frame rate, stage options), not a room: start a rig
# config of your own cameras with `preset: people` (every key you give replaces the preset's;
# examples/people-room.yaml is one), or write one with `mvtrack convert calibration CAMERAS
# rig.yaml --to config --config people.yaml`.
# Units: metres, radians, pixels, seconds.

name: people
fps: 10

# COCO's person; several people at once (not unique). size_m: shoulder width, depth, height.
classes:
  - {name: person, unique: false, size_m: [0.5, 0.4, 1.7]}

# Stage options. Absent keys keep their defaults; `mvtrack config show` prints them all.
calibration: {}
detection: {}
# People: walking at up to ~2 m/s; a detector's box centre wanders by a good part of the box
# (tens of pixels at 1080p), not by a fraction of a pixel; two people stand no closer than a
# body width. How each value was chosen: docs/tracking.md; what it gives: docs/results.md.
tracking:
  input:
    # A person detector's confidence is lower in a crowd than a tableware detector's on a table.
    min_confidence: 0.3
    # People in a crowd overlap in a view: two boxes of one class overlapping by more than 0.7
    # are two people behind each other as often as a duplicate (a detector's own NMS has
    # chosen already; annotations hold both).
    duplicate_box_iou: 1.0
  measurement:
    # The tracked pixel: the box centre (a body's centroid); `bottom` tracks the box's bottom
    # centre, the feet on the floor, for ground-plane work (the ground-plane preset).
    point: centre
    # A detector's box centre wanders in proportion to the box: about 0.04-0.06 of the box
    # height from the projected body centre, about 0.08 sqrt(w h) for a person's box (w ~ 0.36 h).
    # Added in quadrature, a box edge's own few pixels (2 px) matter only for small boxes: the
    # box term is 12-50 px for people 150-600 px tall.
    sigma_px: 2.0
    box_sigma_fraction: 0.08
    # A real detector's low confidence marks a doubtful box (merged or partial, in a crowd),
    # not a noisier one: it counts less, but is gated on the box's noise above alone.
    confidence_widens_gate: false
    # Of two people on one camera's ray the nearer has the taller box. A person's box spans
    # from the floor to the top of their head, so each track's box is predicted from its own
    # height (twice its centre's: box_from_floor), and every whole box's height updates the
    # track: it is the depth along the camera's ray that the box's centre cannot tell. A
    # detector's box height scatters by 5-7 % about a person's; 10 % allows for arms, strides
    # and bending. Boxes off by more than two sigmas (cut by an occluder, merged with a
    # neighbour's) update nothing.
    box_height_log_sigma: 0.1
    box_from_floor: true
    # In a crowd a person's box is often cut at the bottom by someone nearer (or the image
    # edge): head and shoulders only, its centre far above the body's. About one box in eight
    # in a crowd of a dozen. A box shorter than a person at the track is also read as cut,
    # scored and measured by its top centre.
    cut_box_probability: 0.12
    # The centre of a person's box is about half their height above the floor: held there
    # with 0.1 m (people differ in height by about that), one camera fixes a person's
    # position along its ray, and association is not left to the images alone.
    single_camera_depth: height_prior
    height_prior_sigma_m: 0.1
  motion:
    # People never stand quite still: one constant-velocity model, no resting model (which,
    # winning for a few frames, holds a walking person back and hands them to a neighbour).
    model: constant_velocity
    # Walking is smooth: speed changes by about 0.5 m/s within a second; a person's height
    # much less (0.1 m/s within a second: sitting down takes a few), so a track keeps its
    # person's height through a crossing. `mvtrack track` prints how hard the sequence's own
    # tracks accelerate (motion.acceleration_from_sequence: true tracks with that).
    move_acceleration_noise_m_per_s2: 0.5
    move_vertical_acceleration_noise_m_per_s2: 0.1
    # A new person's velocity is unknown up to a brisk walk: 1 m/s (the sequences' 95th
    # percentile of walking speed is 0.9-1.8 m/s on CMC and WILDTRACK; `mvtrack track` prints it).
    initial_velocity_sigma_m_per_s: 1.0
  association:
    # A person's box centre is uncertain by tens of pixels: a wider gate than tableware's.
    gate_chi2: 20.0
  hypotheses:
    # In a crowd one camera's best assignment is often wrong and only later frames tell (who
    # was behind whom): the 32 most likely histories of assignments are kept, ranked by their
    # likelihood (a person hidden behind a nearer one is detected about half the time; how
    # often one in the open is, and how many false boxes a camera gives, a first pass measures
    # on the sequence: hypotheses.from_sequence), and the likeliest at the end wins. About
    # 10 x the time of deciding at once (count: 1).
    count: 32
    # Two people cannot stand in one place: a history in which two tracks' centres are closer
    # than a body's depth (0.4 m; people in view at once are that close in well under 1 % of
    # pairs, never under 0.25 m) pays up to 20 a frame (a soft hard-core prior), so two tracks
    # drawn together by the boxes two people share where they overlap lose to the history
    # that keeps them apart.
    exclusion_distance_m: 0.4
    exclusion_cost: 20.0
  initiation:
    # Rays of two cameras to one person pass within a body's radius: the new track's centre is
    # known to about that.
    position_sigma_m: 0.2
    ray_distance_m: 0.3
    # A new person's boxes agree within three sigmas of each box's own noise (RMS; the box term
    # above: 12-50 px for people 150-600 px tall), whatever the cameras' resolution.
    max_reprojection_sigmas: 3.0
    # A box within a body's width of a tracked person is that person seen again (merged, cut,
    # or a neighbour's), not a new one; people do not stack, so no closer births ever (the
    # TSD's relaxed distance lets a plate start on a plate).
    min_distance_m: 0.5
    relaxed_distance_m: 0.5
  duplicates:
    # Two tracks closer than this for merge_after_s are one person: two people's centres are
    # never this close for long (shoulder to shoulder they are 0.35 m or more apart).
    merge_distance_m: 0.3
  ending:
    # One camera alone fixes a far person only poorly (along its ray): a second must confirm
    # the track within a second, in which a walker covers about a metre.
    max_single_camera_s: 1.0
  # A person at the edge of the volume keeps the track until clearly (a body width) outside.
  volume: {end_margin_m: 0.25}
  # No tracklet linking: in a crowd the nearest new track is as often another person's.
  linking: {enabled: false}
simulation: {}
# Multi-view people tracking is scored at 0.5 m (CMC's CLEAR-MOT); WILDTRACK uses 1 m on the
# ground plane (`mvtrack evaluate --ground-plane --threshold 1`).
evaluation:
  match_threshold_m: 0.5
  classes: [person]
plotting: {}
viewer: {}
annotate: {}
