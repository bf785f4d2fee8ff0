"""Send a Snakemake rule script's messages to its Snakemake log file (and keep errors visible)."""

import logging
import sys


def setup_logging(snakemake) -> logging.Logger:
    """Logger writing to ``snakemake.log[0]`` and to stderr.

    Writing to stderr too makes failures show in Snakemake's output.  The ``simulation``
    package's own messages (the progress of a LAMMPS run) go to the same two places.
    """
    fmt = logging.Formatter("%(asctime)s %(levelname)s %(message)s")
    handlers = (logging.FileHandler(snakemake.log[0], mode="w"), logging.StreamHandler(sys.stderr))
    for handler in handlers:
        handler.setFormatter(fmt)
    for name in (snakemake.rule, "simulation"):
        logger = logging.getLogger(name)
        logger.setLevel(logging.INFO)
        for handler in handlers:
            logger.addHandler(handler)
    return logging.getLogger(snakemake.rule)
