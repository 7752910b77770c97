"""Exporters to other tools' formats and importers from them.

``mtdra`` never imports this package (a test guards it); it imports ``mtdra``, but not
``mtdra.verify``: the strategy file reader and Slugs' names it shares with the verifier are in
``mtdra.formats``. One module per format: ``structuredslugs``, ``slugsin``, ``smv`` (the game,
and the closed loop of a strategy), ``promela`` (the closed loop of a strategy), ``tlsf``;
``slugs_import`` reads both Slugs formats. ``registry`` names them for the command line.
"""
