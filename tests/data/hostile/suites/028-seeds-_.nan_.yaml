name: hostile
grid:
  pieces: [1]
  seeds: [.nan]
planners: [tamp-htn]
encodings: [htn]
timeout: 10
