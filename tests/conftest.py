"""Shared pytest set-up: a non-interactive matplotlib backend and FAST mode for notebooks."""
import os

os.environ.setdefault("MPLBACKEND", "Agg")
os.environ.setdefault("TINYRL_FAST", "1")
