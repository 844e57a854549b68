"""RoboDyn Lab: an interactive teaching app for the dynamics of robot manipulators."""

__version__ = "0.1.0"
