name: hostile
grid:
  pieces: [1]
  seeds: [1]
  b_min: .inf
planners: [tamp-htn]
encodings: [htn]
timeout: 10
