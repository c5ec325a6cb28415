# mvtrack rig configuration: the Table Setting Dataset (SPEC §2).
# Six 1280x720 30 fps webcams, a table and a counter that may move a few centimetres between
# trials, a world-origin tape marker on the floor, 29 tableware classes.
# Units: metres, radians, pixels, seconds. Every stage section is optional; absent keys take
# the defaults shown by `mvtrack config show`.
name: tsd
fps: 30

# Intrinsics shared by every camera unless a camera gives its own `intrinsics:`.
intrinsics: {fx: 750, fy: 750, cx: 640, cy: 360, k1: 0.0903886121, k2: -0.189294119,
             p1: 0, p2: 0, k3: 0, width_px: 1280, height_px: 720}

# initial_pose: the paper's Table 1a guess (x, y, z, pan, tilt, roll). Calibration starts from
# per-camera PnP and only uses this as an alternative start.
cameras:
  - {name: table-side,  initial_pose: {x: 3.0,  y: -1.0, z: 2.0, pan: -1.5707963268, tilt: -0.4487989505, roll: 0.0}}
  - {name: table-top,   initial_pose: {x: 1.0,  y: -1.0, z: 3.0, pan: 1.5707963268,  tilt: -1.5707963268, roll: 0.0}}
  - {name: back,        initial_pose: {x: 0.0,  y: 2.5,  z: 3.0, pan: 3.1415926536,  tilt: -0.7853981634, roll: 0.0}}
  - {name: counter-top, initial_pose: {x: -1.5, y: 0.5,  z: 3.0, pan: 1.5707963268,  tilt: -1.5707963268, roll: 0.0}}
  - {name: ceiling,     initial_pose: {x: 0.0,  y: 0.0,  z: 5.0, pan: 0.0,           tilt: -1.5707963268, roll: 1.5707963268}}
  - {name: front,       initial_pose: {x: 0.5,  y: -2.5, z: 3.0, pan: -0.2617993878, tilt: -0.7853981634, roll: 0.0}}

# Named world points. A movable group's x, y offset is solved per trial with a Gaussian prior.
landmarks:
  - name: table
    movable: true
    offset_prior_sigma_m: 0.05
    points: {ul: [0.38, -1.6, 0.73], ur: [0.38, 0.0, 0.73], lr: [1.18, 0.0, 0.73], ll: [1.18, -1.6, 0.73]}
    outline: [ul, ur, lr, ll]
  - name: counter
    movable: true
    offset_prior_sigma_m: 0.05
    points: {ul: [-1.66, -0.415, 0.74], ur: [-1.66, 1.385, 0.74], lr: [-1.06, 1.385, 0.74], ll: [-1.06, -0.415, 0.74]}
    outline: [ul, ur, lr, ll]
  - name: origin
    movable: false
    points: {ul: [0.0, 0.0, 0.0]}

# Tableware classes. unique: only one instance exists in a trial (multi-view initiation needs
# 2 cameras for these, 3 for the others). size_m: width, depth, height (simulation, boxes).
classes:
  - {name: bowl--salad,          unique: true,  size_m: [0.26, 0.26, 0.10]}
  - {name: bowl--cooker,         unique: true,  size_m: [0.24, 0.24, 0.12]}
  - {name: plate--pasta,         unique: true,  size_m: [0.28, 0.28, 0.04]}
  - {name: bread,                unique: true,  size_m: [0.25, 0.12, 0.10]}
  - {name: butter,               unique: true,  size_m: [0.10, 0.07, 0.05]}
  - {name: jam,                  unique: true,  size_m: [0.07, 0.07, 0.10]}
  - {name: nutella,              unique: true,  size_m: [0.08, 0.08, 0.11]}
  - {name: salt,                 unique: true,  size_m: [0.05, 0.05, 0.10]}
  - {name: shaker--pepper,       unique: true,  size_m: [0.05, 0.05, 0.10]}
  - {name: sugar,                unique: true,  size_m: [0.08, 0.08, 0.10]}
  - {name: cereal,               unique: true,  size_m: [0.20, 0.07, 0.30]}
  - {name: milk,                 unique: true,  size_m: [0.07, 0.07, 0.24]}
  - {name: coffee,               unique: true,  size_m: [0.10, 0.10, 0.15]}
  - {name: wine--bottle,         unique: true,  size_m: [0.08, 0.08, 0.30]}
  - {name: water,                unique: true,  size_m: [0.08, 0.08, 0.28]}
  - {name: knife-bread,          unique: true,  size_m: [0.30, 0.03, 0.02]}
  - {name: "utensil, pasta",     unique: true,  size_m: [0.30, 0.06, 0.03]}
  - {name: ladle,                unique: true,  size_m: [0.30, 0.08, 0.05]}
  - {name: "utensil-spoon, salad", unique: true, size_m: [0.28, 0.06, 0.03]}
  - {name: "utensil-fork, salad",  unique: true, size_m: [0.28, 0.06, 0.03]}
  - {name: bowl--cereal,         unique: false, size_m: [0.15, 0.15, 0.07]}
  - {name: plate,                unique: false, size_m: [0.26, 0.26, 0.03]}
  - {name: teaspoon,             unique: false, size_m: [0.13, 0.03, 0.02]}
  - {name: tablespoon,           unique: false, size_m: [0.18, 0.04, 0.02]}
  - {name: fork,                 unique: false, size_m: [0.19, 0.03, 0.02]}
  - {name: knife,                unique: false, size_m: [0.22, 0.03, 0.02]}
  - {name: glass-water,          unique: false, size_m: [0.08, 0.08, 0.12]}
  - {name: glass--wine,          unique: false, size_m: [0.08, 0.08, 0.20]}
  - {name: cup-coffee,           unique: false, size_m: [0.09, 0.09, 0.09]}

# Merged after detection because even people confuse them (SPEC §2).
class_merges:
  - {from: [salt, sugar], to: salt/sugar}
  - {from: ["utensil-spoon, salad", "utensil-fork, salad"], to: "utensil, salad"}

# Stage options. Absent keys keep their defaults; `mvtrack config show` prints them all.
calibration: {}
detection: {}
tracking: {gate_chi2: 9}
simulation: {}
evaluation: {}
plotting: {}
viewer: {}
annotate: {}
