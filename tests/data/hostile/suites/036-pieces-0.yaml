name: hostile
grid:
  pieces: 0
  seeds: [1]
planners: [tamp-htn]
encodings: [htn]
timeout: 10
