time_step: 
