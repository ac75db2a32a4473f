name: hostile
grid:
  pieces: 11
  seeds: [1]
planners: [tamp-htn]
encodings: [htn]
timeout: 10
