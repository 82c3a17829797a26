"""The sample nature demo: python -m game."""
