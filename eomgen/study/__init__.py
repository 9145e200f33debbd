"""Studies over many parameter sets: sweeps, sensitivities and Monte Carlo tolerance studies.

The layer between :mod:`eomgen.numeric` and :mod:`eomgen.present`: it
evaluates closed-form (or batched numeric) kernels of the symbolic model
over arrays of parameter values.
"""
