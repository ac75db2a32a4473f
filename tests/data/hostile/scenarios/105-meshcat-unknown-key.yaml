meshcat: {password: x}
