name: hostile
grid:
  pieces: [1]
  seeds: [1]
planners: [tamp-htn]
encodings: [htn]
timeout: 0.0000001
