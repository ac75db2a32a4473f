pieces: [{shape: cross, x: 0.70, y: -0.20, yaw_deg: 10.0}]
camera: {width: 16, height: 16, fov: 0.1}
