"""studio: build action models from example motions and perform a character live with your hands."""

__version__ = "0.1.0"
