time_step: 0.0001
pieces: [{shape: cross, x: 0.70, y: -0.20, yaw_deg: 10.0}]
