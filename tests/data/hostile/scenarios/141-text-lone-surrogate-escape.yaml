visualise: "\ud800"
