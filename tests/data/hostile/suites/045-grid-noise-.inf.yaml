name: hostile
grid:
  pieces: [1]
  seeds: [1]
  noise: .inf
planners: [tamp-htn]
encodings: [htn]
timeout: 10
