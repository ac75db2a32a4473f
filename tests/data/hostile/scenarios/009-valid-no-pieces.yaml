camera: {width: 64, height: 48}
pieces: []
