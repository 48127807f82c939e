"""The differential suite: scenarios played against rcssserver 19.0.0 and against ours.

``scenarios/`` holds the scenarios (data), ``runner.py`` plays one against any server command,
``capture.py`` stores references from a real rcssserver in ``tests/data/rcss19/differential/``
and ``conform.py`` replays them all against ``rolesoccer-server`` (``make capture``,
``make conform``).
"""
