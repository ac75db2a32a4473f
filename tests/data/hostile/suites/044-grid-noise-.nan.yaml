name: hostile
grid:
  pieces: [1]
  seeds: [1]
  noise: .nan
planners: [tamp-htn]
encodings: [htn]
timeout: 10
