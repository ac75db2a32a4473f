pieces: [{shape: cross, x: 0.70, y: -0.20, yaw_deg: 10.0}]
camera: {width: 64, height: 48, fov: -1.0}
