"""studio: build action models from example motions and perform a character live with your hands."""

__version__ = "0.1.0"
DISTRIBUTION = "handpuppet-studio"  # the name on the package index; the import package is `studio`
