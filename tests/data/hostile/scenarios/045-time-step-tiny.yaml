time_step: 1e-9
