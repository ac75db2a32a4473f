name: hostile
grid:
  pieces: [1]
  seeds: [1]
planners: [nope]
encodings: [htn]
timeout: 10
