time_step: [0.004]
