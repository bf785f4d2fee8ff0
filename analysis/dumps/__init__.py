"""The LAMMPS dumps: frame classes, the block scanner, the parsers and the pairing of a
run's atom and contact frames.
"""
