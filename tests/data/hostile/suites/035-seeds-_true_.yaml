name: hostile
grid:
  pieces: [1]
  seeds: [true]
planners: [tamp-htn]
encodings: [htn]
timeout: 10
