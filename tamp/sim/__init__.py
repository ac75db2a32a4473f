"""The Drake side of tamp: model files, scenarios, the station (plant + scene graph + camera),
the Meshcat viewer and the camera renderer.

Submodules import pydrake; importing this package alone does not.
"""
