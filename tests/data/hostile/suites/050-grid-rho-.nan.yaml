name: hostile
grid:
  pieces: [1]
  seeds: [1]
  rho: .nan
planners: [tamp-htn]
encodings: [htn]
timeout: 10
