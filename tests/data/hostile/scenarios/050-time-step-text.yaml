time_step: fast
