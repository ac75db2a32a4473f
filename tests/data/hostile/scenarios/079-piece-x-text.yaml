camera: {width: 64, height: 48}
pieces:
  - {shape: cross, x: left, y: 0.1}
