"""Perception (thesis section 5.3): the OpenCV pipeline that turns RGB-D frames into blobs.

The stages are pure functions on numpy arrays (``filters``, ``segmentation``, ``geometry``,
``centroids``, ``matching``, ``observation``, ``pipeline``); only ``camera`` (noisy frames
from the station's RgbdSensor) and ``scenes`` (stations posed for tests and benchmarks) touch
Drake. Nothing here imports a planner, and this package's ``__init__`` imports nothing, so
``import tamp.perception`` costs nothing.
"""
