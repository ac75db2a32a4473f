pieces:
  - {shape: cross, x: 0.7, y: -0.2}
  - {shape: star5, x: 0.85, y: 0.2, name: cross}
