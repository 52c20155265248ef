"""Runs of several solves and comparisons: the paper's offset-caster study."""
