camera: {width: 64, height: 48}
pieces:
  - {shape: cross, x: 18446744073709551616, y: 0.1}
