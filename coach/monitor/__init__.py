"""The browser monitor and log player: ``rolesoccer monitor`` (a live game over the monitor
protocol) and ``rolesoccer replay`` (a game log), one page for both (``static/``: plain HTML,
CSS and JavaScript on a canvas, served from memory, no build step, no network access).

``frames`` turns every monitor and log format into the page's frame, ``logfile`` reads a whole
log, ``live`` is the UDP monitor client, ``web`` the HTTP and websocket server, ``watch`` and
``replay`` the two commands.
"""
