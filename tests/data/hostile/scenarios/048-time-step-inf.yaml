time_step: .inf
