time_step: !!binary AAAA
