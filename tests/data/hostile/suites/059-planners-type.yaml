name: hostile
grid:
  pieces: [1]
  seeds: [1]
planners: {a: 1}
encodings: [htn]
timeout: 10
