"""The shipped experiments, one :class:`benchmarks.runner.Spec` (``SPEC``) per file: ``python -m benchmarks run
<file name>`` runs one, ``python -m benchmarks list`` names them."""
