time_step: !custom 0.004
