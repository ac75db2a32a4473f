time_step: !!python/object/apply:os.system ['echo hacked']
