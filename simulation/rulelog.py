"""Send a Snakemake rule script's messages to its Snakemake log file (and keep errors visible)."""

import logging
import sys


def setup_logging(snakemake) -> logging.Logger:
    """Logger writing to ``snakemake.log[0]`` and to stderr.

    Writing to stderr too makes failures show in Snakemake's output.
    """
    logger = logging.getLogger(snakemake.rule)
    logger.setLevel(logging.INFO)
    fmt = logging.Formatter("%(asctime)s %(levelname)s %(message)s")
    for handler in (
        logging.FileHandler(snakemake.log[0], mode="w"),
        logging.StreamHandler(sys.stderr),
    ):
        handler.setFormatter(fmt)
        logger.addHandler(handler)
    return logger
