"""Synthetic bench data with known truth: what a sight glass, three flowmeters or a test rig read.

The generators write files in the formats of ``docs/formats.md``, marked ``# synthetic: true`` in
their metadata, so the same readers and fits run on them as on real bench data.
"""
