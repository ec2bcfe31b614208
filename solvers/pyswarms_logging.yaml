# Logging configuration handed to pyswarms through LOG_CFG (see solvers/swarm.py): instead of
# its default (root logger at INFO, a stderr handler and ./report.log) it only quiets its own
# loggers and leaves the rest of the process's logging as it was.
version: 1
incremental: true
loggers:
  pyswarms:
    level: WARNING
