camera: {width: 64, height: 48, depth_min: 1.0, depth_max: 1.0}
