camera: {width: 64, height: 48}
pieces:
  - {shape: cross, x: 1.7976931348623157e308, y: 0.1}
