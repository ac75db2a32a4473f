camera: [640, 480]
