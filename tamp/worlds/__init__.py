"""Worlds the executive acts in: the protocol and the abstract (sampled) world."""

from tamp.worlds.abstract import AbstractWorld, FaultConfig
from tamp.worlds.base import Outcome, TableObservation, World, parse_action

__all__ = ["AbstractWorld", "FaultConfig", "Outcome", "TableObservation", "World", "parse_action"]
