pieces: *nothing
