name: hostile
grid:
  pieces: [1]
  seeds: [1]
planners: [tamp-htn]
encodings: [htn]
timeout: 1000000000
