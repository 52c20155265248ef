"""Numerical analysis of fixed layouts: cached CasADi functions, ``analyze``, steering sweeps,
comparisons and the compiled forward path."""
