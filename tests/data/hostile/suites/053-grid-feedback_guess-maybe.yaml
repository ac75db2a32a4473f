name: hostile
grid:
  pieces: [1]
  seeds: [1]
  feedback_guess: maybe
planners: [tamp-htn]
encodings: [htn]
timeout: 10
