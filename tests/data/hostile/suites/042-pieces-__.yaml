name: hostile
grid:
  pieces: []
  seeds: [1]
planners: [tamp-htn]
encodings: [htn]
timeout: 10
