"""Explanation above the dynamics core: the lecture's equations, numbers substituted, slide notes and exports
of the teaching Newton–Euler trace (the core computes, this layer explains)."""
