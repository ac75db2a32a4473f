time_step: !!python/name:os.system
