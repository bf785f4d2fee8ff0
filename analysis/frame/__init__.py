"""The physics of one frame: contacts, mechanics, stress, the energy budget, the heat flux,
the per-particle energies, the gap and the flow's area.
"""
