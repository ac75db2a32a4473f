time_step: .nan
