camera: {width: 64, height: 48}
pieces:
  - {shape: cross, x: 0.8, y: 0.1, name: dddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddd}
