# mvtrack rig configuration preset for truth on the ground plane: where each person stands,
# with boxes the images of a cylinder standing there (a box's bottom centre is the image of the
# ground point; its centre is not quite the image of any one point). Tracks the boxes' bottom
# centres on the floor, on a preset of the scene: `preset: [people, ground-plane]`. Evaluate
# with `mvtrack evaluate --ground-plane`. Units: metres, radians, pixels, seconds.
preset: people
tracking:
  measurement:
    point: bottom
    # A track on the floor has no height of its own to predict its boxes from: they are
    # compared with the class's, whose log-ratio sigma then spans adults' heights (about 10 %
    # either way) as well as a box's scatter.
    box_from_floor: false
    box_height_log_sigma: 0.2
    # The height prior holds tracks on the floor (z = 0 for the bottom point).
    single_camera_depth: height_prior
