"""Symbolic answers: formulas typed by students (the two-link arm's M(θ), n(θ, θ̇), g(θ), τ, ¹v̇₁,
the Lagrange derivative step), read by a parser of its own grammar (:mod:`.parser`, never ``eval``),
compared with the reference term by term after a canonical trig form (:mod:`.canonical`), with
feedback per term (:mod:`.check`). The accepted spellings of the symbols are in :mod:`.names`.
"""
