camera: {width: 64, height: 48}
pieces:
  - {shape: cross, x: 10000000000000000000000000000000000000000, y: 0.1}
