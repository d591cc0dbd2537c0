"""Developer command lines, run as ``python -m tools.NAME`` from the repository root.

normals      the analytic normals against finite differences, complex step and mpmath
stiff        the pipeline's extreme cases, rendered headless, pass/fail
convergence  image error against egg resolution and shading mode, beside the frame time
"""
