visualise: sometimes
