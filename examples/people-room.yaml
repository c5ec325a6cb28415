# An example rig config on the people preset: four 1920x1080 cameras at 2.2 m in the corners
# of an 8 x 4 m room, looking at its centre. Copy it and replace `cameras:` and `landmarks:`
# with your room's (`mvtrack convert calibration ... --to config --config people.yaml` writes
# the cameras of a calibration); every other option comes from the preset (`mvtrack config
# show --config examples/people-room.yaml` prints them all).
# Units: metres, radians, pixels, seconds.
preset: people
name: people-room

intrinsics: {fx: 1400, fy: 1400, cx: 960, cy: 540, k1: 0, k2: 0, p1: 0, p2: 0, k3: 0,
             width_px: 1920, height_px: 1080}

cameras:
  - {name: cam1, initial_pose: {x: 0.2, y: 0.2, z: 2.2, pan: 1.1284221038,  tilt: -0.278000651, roll: 0.0}}
  - {name: cam2, initial_pose: {x: 7.8, y: 0.2, z: 2.2, pan: -1.1284221038, tilt: -0.278000651, roll: 0.0}}
  - {name: cam3, initial_pose: {x: 7.8, y: 3.8, z: 2.2, pan: -2.0131705498, tilt: -0.278000651, roll: 0.0}}
  - {name: cam4, initial_pose: {x: 0.2, y: 3.8, z: 2.2, pan: 2.0131705498,  tilt: -0.278000651, roll: 0.0}}

# The floor of the room (z = 0), drawn in the plots.
landmarks:
  - name: floor
    movable: false
    points: {ul: [0.0, 0.0, 0.0], ur: [8.0, 0.0, 0.0], lr: [8.0, 4.0, 0.0], ll: [0.0, 4.0, 0.0]}
    outline: [ul, ur, lr, ll]
