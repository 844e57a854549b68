"""Lessons and exercises that follow the lecture (content in ``lessons/``, pages in ``static/lessons/``).

* :mod:`.content` loads the lesson folders (TOML + Markdown, German and English),
* :mod:`.markdown` and :mod:`.placeholders` turn a body into HTML, filling ``{{…}}`` placeholders with
  numbers from :mod:`app.dynamics` at render time (parsed in :mod:`.placeholder_spec`, computed by
  :mod:`.placeholder_kinds`),
* :mod:`.exercises` makes seeded exercise instances (types in :mod:`.exercise_types`, one generator
  module per lesson topic in :mod:`.generators`) and checks answers on the server, :mod:`.units` parses
  numbers with units,
* :mod:`.widgets` computes what the interactive figures show,
* the programming-exercise checker and its subprocess runner are :mod:`app.check`.

This package is kept light to import (no :mod:`app.dynamics` at import time).
"""
