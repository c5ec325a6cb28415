# mvtrack rig configuration preset for detections that are annotated boxes, not a detector's:
# no false boxes, and each box the image of the object's extent in every view. For a dataset's
# annotations used as detections, on a preset of the scene: `preset: [people, annotated-boxes]`
# (`mvtrack convert wildtrack` writes that). Its stage sections only; every other key is the
# base preset's. Units: metres, radians, pixels, seconds.
preset: people
tracking:
  # Exact boxes of several views are grouped across cameras and matched in 3D, where people
  # stand apart, before the per-camera association.
  association: {mode: multi_view}
  # Two agreeing cameras are proof enough of a person when no box is false (a person near the
  # edge of the area, or hidden in the other views, is seen by two).
  initiation: {multi_class_min_cameras: 2}
  # An annotated box is never cut at the bottom by an occluder: annotations give the whole
  # extent of a person behind another.
  measurement: {cut_box_probability: 0.0}
