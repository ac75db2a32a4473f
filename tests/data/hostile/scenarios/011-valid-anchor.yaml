pieces: &p []
