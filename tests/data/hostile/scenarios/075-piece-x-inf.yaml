camera: {width: 64, height: 48}
pieces:
  - {shape: cross, x: .inf, y: 0.1}
