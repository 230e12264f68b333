"""The package's version (also ``p2cfg.__version__``), in a module of its own so that every
layer may name it without importing the root package, which sits on top (the public API)."""

__version__ = "0.1.0"
