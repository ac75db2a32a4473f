camera: {width: 64, height: 48}
pieces:
  - {shape: cross, x: 1.62, y: 0.1}
