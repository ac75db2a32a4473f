camera: {width: 64, height: 48}
pieces:
  - {shape: "cro\u0007ss", x: 0.8, y: 0.1}
