name: hostile
grid:
  pieces: 'ten'
  seeds: [1]
planners: [tamp-htn]
encodings: [htn]
timeout: 10
