time_step: true
