instance: x.json
pieces: [{shape: cross, x: 0.70, y: -0.20, yaw_deg: 10.0}]
