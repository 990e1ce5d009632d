"""The ``grasp-opt`` command line. It may use every package (it drives the simulator for the demo)."""
