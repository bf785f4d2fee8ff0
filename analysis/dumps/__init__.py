"""The LAMMPS dumps: their format and frame classes (:mod:`.dumpformat`), the scanner of
their text (:mod:`.blocks`), the readers of atom and contact frames and the pairing of a
run's two dumps (:mod:`.readers`).
"""
