name: hostile
grid:
  pieces: [1]
  seeds: [99999999999999999999999]
planners: [tamp-htn]
encodings: [htn]
timeout: 10
