"""Checkers for the notebooks' exercises: each prints whether an answer is right, never raises."""
