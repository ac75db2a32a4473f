name: hostile
grid:
  pieces: [1]
  seeds: null
planners: [tamp-htn]
encodings: [htn]
timeout: 10
