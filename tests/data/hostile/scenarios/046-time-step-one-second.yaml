time_step: 1.0
