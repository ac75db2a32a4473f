name: hostile
grid:
  pieces: [1]
  seeds: []
planners: [tamp-htn]
encodings: [htn]
timeout: 10
