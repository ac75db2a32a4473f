"""The replay page: an episode's plan, belief and events beside Meshcat's 3-D animation.

``model`` reads a saved event log (``tamp run --log``) into what the page shows at each
moment, on one clock that maps the log onto the recording's simulated time; ``page``
writes the page, the panel (plain HTML, CSS and JavaScript of this package, in
``assets/``) joined to the self-contained Meshcat replay of a Drake episode, or alone for
the abstract world; ``check`` opens a page in headless Chromium at chosen moments and
reads back what the panel shows. Nothing here imports Drake: a page is built from files.
"""
