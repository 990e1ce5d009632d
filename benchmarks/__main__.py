"""``python -m benchmarks run <spec>``: :mod:`benchmarks.runner.cli`."""

from benchmarks.runner.cli import main

raise SystemExit(main())
