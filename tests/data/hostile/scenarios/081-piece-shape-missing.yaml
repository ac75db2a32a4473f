camera: {width: 64, height: 48}
pieces:
  - {x: 0.8, y: 0.1}
