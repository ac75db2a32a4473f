pieces:
  - {shape: cross, x: 0.7, y: -0.2, name: d1}
  - {shape: star5, x: 0.85, y: 0.2, name: d1}
