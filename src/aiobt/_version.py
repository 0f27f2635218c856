"""The version of aiobt."""

__version__ = "0.1.0"
