"""A run's files and definitions: the run directory and its atomic writer, ``meta.json``
typed (RunMeta), the analysis settings, the CSV table format, the cell grid and geometry
names, the contact law, the dimension (disks or spheres) and the estimate R_E.
"""
