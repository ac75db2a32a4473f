name: hostile
grid:
  pieces: [.inf]
  seeds: [1]
planners: [tamp-htn]
encodings: [htn]
timeout: 10
