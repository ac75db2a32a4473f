time_step: {value: 0.004}
