"""Evaluation: held-out action accuracy (the matrix R) and closed-loop success (the matrix S)."""
