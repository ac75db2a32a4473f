pieces:
  - {shape: cross, x: 1.0, y: 0}
  - {shape: star5, x: 1.03, y: 0}
