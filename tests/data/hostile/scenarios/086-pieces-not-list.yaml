pieces: {shape: cross, x: 0.8, y: 0.1}
