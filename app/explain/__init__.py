"""Explanation above the dynamics core (the core computes, this layer explains).

The teaching Newton–Euler trace (:class:`app.dynamics.newton_euler.Trace`):

* :mod:`.equations` — every equation of both passes as a record: the lecture's LaTeX, the numbers
  substituted, inputs, result, where to draw it; the slide's symbolic two-link example;
* :mod:`.notes` — the German/English slide notes and simplifications shown beside the equations;
* :mod:`.export` — the trace as CSV (and back), JSON and a LaTeX table;
* :mod:`.tex` — LaTeX for numbers, vectors, matrices and indexed symbols.

The symbolic Lagrange model: :mod:`.lagrange_tex`. Symbols, units and quantity keys come from
:mod:`app.notation`.
"""
