"""A study's defaults, in one place for the study functions and the command
line's options and help (docs/study.md). Imports nothing, so the command
line reads them without loading the study's libraries."""

# Downrange stations of the per-station outputs, m.
DEFAULT_STATIONS_M = (1.0, 2.0, 4.0)
# Runs per chunk: the unit of storage, of --resume and of a worker's task.
DEFAULT_CHUNK = 64
# Seed of a Monte Carlo study's draws and of a Latin hypercube: a study run
# without one is still reproducible, and records the seed it used.
DEFAULT_SEED = 0
