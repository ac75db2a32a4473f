"""The executive: interleaved planning and execution (``loop``), its event log (``events``)
and the log as text (``timeline``)."""
