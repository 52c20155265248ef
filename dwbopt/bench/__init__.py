"""Measurements and the reference methods, off the product's import path."""
