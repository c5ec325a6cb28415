name: tsd
fps: 30
intrinsics: {fx: 750, fy: 750, cx: 640, cy: 360, [k1]: 0.09}
