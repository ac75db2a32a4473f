pieces: &p [*p]
