time_step: 0
