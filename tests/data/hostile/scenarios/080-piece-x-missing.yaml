camera: {width: 64, height: 48}
pieces:
  - {shape: cross, y: 0.1}
